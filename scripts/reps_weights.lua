-- What do the REPS weights reward? One batch from the noisy PD law, one REPS iteration, and the
-- correlation of each sample's log weight with: the part of its exploration noise that pointed
-- at the target (the action's quality), its reward, its distance to the target, and its
-- one-step progress. Weights that follow the action's quality are what a policy update needs;
-- weights that follow the state (reward, distance) only reweight where the data came from.
-- The same for the advantage weights (learn/src/advantage.rs) on the same batch.
--
--   stp run scripts/reps_weights.lua [MODEL] [SEED] [SAMPLES] [SAMPLE PERIOD s]
local model = stp.args[1] or "ideal"
local seed = tonumber(stp.args[2] or "3")
local count = tonumber(stp.args[3] or "2000")
local period = tonumber(stp.args[4] or "0.1")
local realism = model == "ideal" and "none" or "realistic"

-- configs/train.ron (its field names) with this run's field and sample period; the GPs learn
-- the actions (no base law, so no law search).
local cfg = stp.config()
cfg.model, cfg.realism, cfg.seed = model, realism, seed
cfg.sampling.sample_period_s = period
cfg.learner.base, cfg.law_search = "none", nil
local samples = stp.sample{ config = cfg, count = count }
local _, report = stp.reps(samples, { config = cfg })
cfg.learner.weighting = "advantage"
local _, advantage = stp.reps(samples, { config = cfg })

-- The PD law of configs/pd.ron (what the noise was added to).
local kp, kd, vmax = 3.0, 0.3, 2.2
local function pd(s)
  local px, py = kp * s[1] - kd * s[4], kp * s[2] - kd * s[5]
  local n = math.sqrt(px * px + py * py)
  if n > vmax then px, py = px * vmax / n, py * vmax / n end
  return px, py
end

local function corr(a, b)
  local n, ma, mb = #a, 0, 0
  for i = 1, n do ma, mb = ma + a[i], mb + b[i] end
  ma, mb = ma / n, mb / n
  local sab, saa, sbb = 0, 0, 0
  for i = 1, n do
    sab = sab + (a[i] - ma) * (b[i] - mb)
    saa = saa + (a[i] - ma) ^ 2
    sbb = sbb + (b[i] - mb) ^ 2
  end
  return sab / math.sqrt(saa * sbb)
end

local toward, logw_far, adv_far, rewards, distances, progress, logw = {}, {}, {}, {}, {}, {}, {}
for i = 1, samples:count() do
  local s, a, r, s2 = samples:row(i)
  local d = math.sqrt(s[1] ^ 2 + s[2] ^ 2)
  local w = math.log(report.weights[i] + 1e-300)
  if d > 0.5 then
    local px, py = pd(s)
    toward[#toward + 1] = ((a[1] - px) * s[1] + (a[2] - py) * s[2]) / d
    logw_far[#logw_far + 1] = w
    adv_far[#adv_far + 1] = math.log(advantage.weights[i] + 1e-300)
  end
  rewards[#rewards + 1] = r
  distances[#distances + 1] = d
  progress[#progress + 1] = d - math.sqrt(s2[1] ^ 2 + s2[2] ^ 2)
  logw[#logw + 1] = w
end
print(string.format("REPS: eta %.3f, KL %.3f, converged %s, constraint %.1e",
  report.eta, report.kl, tostring(report.converged), report.constraint_violation))
print(string.format("corr(log weight, noise towards the target) %.3f  (%d samples over 0.5 m out)",
  corr(toward, logw_far), #toward))
print(string.format("corr(log weight, reward) %.3f, distance %.3f, one-step progress %.3f",
  corr(rewards, logw), corr(distances, logw), corr(progress, logw)))
print(string.format("advantage weights (KL %.3f): corr(log weight, noise towards the target) %.3f",
  advantage.kl, corr(toward, adv_far)))
