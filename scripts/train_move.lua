-- Training gp_move over LCM (the paper's section 5.2 loop): a simulated field in lockstep whose
-- team runs plays/training/train.lua (policy_trainer on every robot); each iteration collects samples on
-- SAMPLES, runs REPS, writes the policy file, announces it on POLICY (the team reloads it and
-- explores with it), and evaluates it on rollouts independent of the training data.
--
--   stp run scripts/train_move.lua [ITERATIONS] [SAMPLES] [OUT.ron] [EVAL_ROLLOUTS] [WEIGHTING]
--
-- WEIGHTING: "joint" (the dual's weights, eq. 9; configs/train.ron's) or "advantage" (the
-- trainers send the mean action each sample explored around, which it needs).
-- `stp train` is the same learning on the in-process fast path (no LCM), for long runs.
--
-- On an external field (`stp sim` in another process, a bridge, a real field) the whole
-- two-stage training of `stp train --url` (law search, then the GP correction), with a
-- checkpoint after every iteration:
--
--   stp run scripts/train_move.lua url=URL [robots=0,1,2] [team=yellow] [out=OUT.ron]
--       [config=TRAIN.ron] [iterations=N] [resume=true]

-- Named arguments (`key=value`) choose the external field.
local named = {}
for _, a in ipairs(stp.args) do
  local k, v = a:match("^(%w+)=(.*)$")
  if k then named[k] = v end
end
if named.url then
  local robots = {}
  for id in (named.robots or "0"):gmatch("%d+") do robots[#robots + 1] = math.tointeger(tonumber(id)) end
  local config = stp.config(named.config)
  if named.iterations then config.iterations = math.tointeger(tonumber(named.iterations)) end
  local out = named.out or "target/train-move.ron"
  local log = stp.train{ config = config, out = out, url = named.url, team = named.team or "yellow",
    robots = robots, resume = named.resume == "true" }
  for _, line in ipairs(log) do
    print(string.format("iteration %d: eval return %.2f, offset %.4f m, %.0f robot-s",
      line.iteration, line.eval_return, line.eval_mean_offset_m, line.robot_seconds))
  end
  print("policy: " .. out)
  return
end

local iterations = tonumber(stp.args[1] or "4")
local per_iteration = tonumber(stp.args[2] or "2000")
local out = stp.args[3] or "target/train-move.ron"
local rollouts = tonumber(stp.args[4] or "50")
local weighting = stp.args[5]
local log_path = out:gsub("%.ron$", "") .. "-log.json"

-- The sampling of configs/train.ron: a sample every 0.1 s, a new rollout with 5 % per sample,
-- the policy's deviation halved for exploration.
local field = stp.training_field{ robots = 3, model = "wheels", realism = "realistic", seed = 1,
  sample_period_s = 0.1, reset_probability = 0.05, exploration = 0.5 }
-- The evaluation of configs/train.ron (its field names), with the rollouts asked for.
local config = stp.config()
config.evaluation.rollouts = rollouts
if weighting ~= nil then config.learner.weighting = weighting end
local pd = stp.evaluate{ config = config }
print(string.format("pd_move: return %.2f, mean offset %.4f m, median time %s s",
  pd.mean_return, pd.mean_offset_m, tostring(pd.median_time_s)))

local log = {}
for k = 0, iterations - 1 do
  local samples, stats = field:collect(per_iteration)
  local policy, report = stp.reps(samples, { config = config, iteration = k })
  policy:save(out)
  field:announce(out, k + 1)
  local e = stp.evaluate{ policy = out, config = config }
  log[#log + 1] = {
    iteration = k, samples = stats.samples, dropped_batches = stats.dropped_batches,
    batch_mean_reward = stats.mean_reward, eta = report.eta, kl = report.kl,
    lambda = report.lambda, eval_return = e.mean_return, eval_mean_offset_m = e.mean_offset_m,
    eval_median_time_s = e.median_time_s, eval_failures = e.failures,
  }
  print(string.format("iteration %d: %d samples (%d batches dropped), mean reward %.3f, eta %.3f, KL %.3f, eval return %.2f, offset %.4f m",
    k, stats.samples, stats.dropped_batches, stats.mean_reward, report.eta, report.kl,
    e.mean_return, e.mean_offset_m))
end
stp.write_json(log_path, { pd_move = pd, iterations = log })
print("policy: " .. out .. ", log: " .. log_path)
