-- The paper's experiments (section 5) on the `ideal` model, as PNG and SVG figures plus the
-- data behind them (JSON):
--   fig10: mean evaluation reward over the REPS updates for the squared-exponential and the
--          squashed kernel, each with and without the linear part (mean over the seeds);
--   fig11: the median final offset per configuration after the last update, with its 95 %
--          interval over the seeds (each seed's median over its evaluation moves);
--   fig11_offset_over_updates: the same median over the updates (its logarithm);
--   fig12: lambda over the updates;
--   fig7 / fig8: the policy's vx over (dx, vx) with the samples as circles sized by weight,
--          squashed kernel without and with the linear part, with a colour scale.
-- As in the paper the GPs model the actions themselves (base = "none") and only lambda is chosen
-- by the marginal likelihood (scale_bounds = nil: the kernel scale stays fixed). The first
-- batch comes from the policy's prior, which knows nothing: zero mean, deviations 1 m/s and
-- 2 rad/s. Iteration 0 of the figures is that prior (standing still); iteration k the policy
-- after k REPS updates. Exploration: twice the GP's deviation, every iteration.
--
-- On top of the paper's setting, for every configuration alike: `precision_setting` below
-- (docs/research-log.md, "The paper's experiments, from scratch").
--
--   stp run scripts/paper_figures.lua [SEEDS] [ITERATIONS] [OUT_DIR] [CONFIGURATIONS]
-- CONFIGURATIONS: the numbers of the configurations to run (below, 1-5), comma separated, for
-- a probe of one (`4`: squashed + linear); by default all five.
local seeds = tonumber(stp.args[1] or "6")
local iterations = tonumber(stp.args[2] or "20")
local out = stp.args[3] or "target/figures"
local only = nil
if stp.args[4] then
  only = {}
  for n in string.gmatch(stp.args[4], "%d+") do only[tonumber(n)] = true end
end

-- Three changes for precision, the same for every configuration (docs/research-log.md):
-- the anchor (the zero action at the target at rest, a support point of every GP) counts as
-- 50 samples of full weight instead of one, so the mean action there is zero and the robot's
-- resting point is the target (with one, the policies came to rest a steady 5-10 cm off);
-- and the final offset is measured, as the paper's fig. 11 defines it, where the robot comes
-- to rest: each evaluation move drives on after its 5 s (whose rewards make the return) until
-- the robot is at rest, at most 20 s in all; and the GPs are fitted to the behaviour's mean
-- plus half the exploration noise instead of the actions themselves (`noise_step`, a step size
-- on the policy): with the whole noise each update refitted the policy to a new batch and the
-- resting points of one seed jumped between millimetres and 30 cm from update to update.
local function precision_setting(cfg)
  cfg.learner.anchor_weight = 50
  cfg.evaluation.settle_seconds = 20
  cfg.learner.noise_step = 0.5
end

-- `short`: the name under fig. 11's bar, with its value.
local configs = {
  { name = "exp-quad", short = "exp-quad", squash = false, linear = false },
  { name = "exp-quad + linear", short = "exp-quad + lin.", squash = false, linear = true },
  { name = "squashed", short = "squashed", squash = 1.0, linear = false },
  { name = "squashed + linear", short = "squashed + lin.", squash = 1.0, linear = true },
  { name = "squashed, weights of eq. 9", short = "sq., eq. 9 weights", squash = 1.0, linear = false,
    weighting = "joint" },
}

-- An offset for a label: mm below 10 cm, else m.
local function length(m)
  if m < 0.1 then return string.format("%.1f mm", 1000 * m) end
  return string.format("%.2f m", m)
end

local function mean(t)
  local s = 0
  for _, v in ipairs(t) do s = s + v end
  return s / math.max(#t, 1)
end

local function median(t)
  local c = {}
  for i, v in ipairs(t) do c[i] = v end
  table.sort(c)
  local n = #c
  if n == 0 then return 0 end
  if n % 2 == 1 then return c[(n + 1) / 2] end
  return (c[n / 2] + c[n / 2 + 1]) / 2
end

-- Student's t quantile (two-sided 95 %) for n - 1 degrees of freedom: with six seeds 1.96
-- would make the interval a quarter too narrow.
local T95 = { 12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
  2.201, 2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086 }

-- Half width of the 95 % interval of the mean of t over its entries (the seeds).
local function ci95(t)
  local m, n = mean(t), #t
  if n < 2 then return 0 end
  local s = 0
  for _, v in ipairs(t) do s = s + (v - m) ^ 2 end
  return (T95[n - 1] or 1.96) * math.sqrt(s / (n - 1) / n)
end

local data = { seeds = seeds, iterations = iterations, configs = {} }
local reward_series, lambda_series, median_series, offset_bars = {}, {}, {}, {}
local summary = {}
for number, c in ipairs(configs) do
  if only and not only[number] then goto next_config end
  local rewards, lambdas, medians, means = {}, {}, {}, {}
  for k = 0, iterations do rewards[k], lambdas[k], medians[k], means[k] = {}, {}, {}, {} end
  for seed = 1, seeds do
    -- configs/train.ron with the paper's setting, in its own field names.
    local cfg = stp.config()
    cfg.model, cfg.realism, cfg.seed, cfg.iterations = "ideal", "none", seed, iterations
    cfg.learner.base, cfg.law_search = "none", nil  -- the law search belongs to the braking base
    cfg.learner.squash = c.squash or nil            -- false: the plain squared exponential
    cfg.learner.linear = c.linear
    cfg.learner.scale_bounds = nil                   -- the kernel's fixed scale, as in the paper
    cfg.learner.weighting = c.weighting or "advantage"
    cfg.samples_per_iteration, cfg.keep_batches, cfg.evaluation.rollouts = 1500, 2, 50
    cfg.first_batch, cfg.initial_noise = "prior", { 1.0, 1.0, 2.0 }
    cfg.exploration = { start = 2.0, decay = 1.0, min = 2.0 }
    precision_setting(cfg)
    local log, prior = stp.train{ config = cfg }
    rewards[0][#rewards[0] + 1] = prior.mean_return
    medians[0][#medians[0] + 1] = prior.median_offset_m
    means[0][#means[0] + 1] = prior.mean_offset_m
    for k, line in ipairs(log) do
      rewards[k][#rewards[k] + 1] = line.eval_return
      lambdas[k][#lambdas[k] + 1] = line.lambda[1]
      medians[k][#medians[k] + 1] = line.eval_median_offset_m
      means[k][#means[k] + 1] = line.eval_mean_offset_m
    end
    local last = log[#log]
    print(string.format(
      "%s, seed %d: return %.2f (standing still) -> %.2f -> %.2f, final offset median %.4f m, mean %.4f m",
      c.name, seed, prior.mean_return, log[1].eval_return, last.eval_return,
      last.eval_median_offset_m, last.eval_mean_offset_m))
  end
  local xs, ys, es, mys, mes = {}, {}, {}, {}, {}
  for k = 0, iterations do
    xs[k + 1], ys[k + 1], es[k + 1] = k, mean(rewards[k]), ci95(rewards[k])
    mys[k + 1], mes[k + 1] = mean(medians[k]), ci95(medians[k])
  end
  local lx, ls = {}, {}
  for k = 1, iterations do lx[k], ls[k] = k, mean(lambdas[k]) end
  reward_series[#reward_series + 1] = { name = c.name, x = xs, y = ys, err = es }
  lambda_series[#lambda_series + 1] = { name = c.name, x = lx, y = ls }
  -- The offsets span three decades (2.6 m standing still, millimetres at best): their
  -- logarithm, of the mean over the seeds.
  local logs = {}
  for k = 1, #mys do logs[k] = math.log(math.max(mys[k], 1e-5), 10) end
  median_series[#median_series + 1] = { name = c.name, x = xs, y = logs }
  local final_medians, final_means = medians[iterations], means[iterations]
  offset_bars[#offset_bars + 1] = { name = c.short .. ": " .. length(mean(final_medians)),
    y = mean(final_medians), err = ci95(final_medians) }
  local row = {
    name = c.name, weighting = c.weighting or "advantage", iterations_x = xs,
    mean_return = ys, return_ci95 = es, mean_lambda_vx = ls,
    median_offset_m = mys, median_offset_ci95_m = mes,
    final_median_offsets_m = final_medians, final_mean_offsets_m = final_means,
    final_median_offset_m = mean(final_medians), final_median_offset_ci95_m = ci95(final_medians),
    final_median_offset_median_over_seeds_m = median(final_medians),
    final_mean_offset_m = mean(final_means), final_mean_offset_ci95_m = ci95(final_means),
  }
  data.configs[#data.configs + 1] = row
  summary[#summary + 1] = row
  ::next_config::
end

print(string.format("after %d updates, over %d seeds (each seed: its %d evaluation moves; 95 %% t intervals):",
  iterations, seeds, 50))
for _, r in ipairs(summary) do
  print(string.format("  %-28s median offset %.4f +- %.4f m (median over seeds %.4f), mean offset %.4f +- %.4f m, return %.2f",
    r.name, r.final_median_offset_m, r.final_median_offset_ci95_m,
    r.final_median_offset_median_over_seeds_m, r.final_mean_offset_m, r.final_mean_offset_ci95_m,
    r.mean_return[#r.mean_return]))
end

stp.plot{ path = out .. "/fig10_reward", title = "Evaluation reward over iterations (ideal model)",
  x_label = "REPS updates (0: the prior, standing still)", y_label = "mean return of 50 rollouts",
  series = reward_series }
stp.plot{ kind = "bars", path = out .. "/fig11_final_offset",
  title = string.format("Median final offset after %d updates (95 %% interval over %d seeds)", iterations, seeds),
  y_label = "median final offset (m)", series = offset_bars }
stp.plot{ path = out .. "/fig11_offset_over_updates",
  title = "Median final offset over the updates (mean over the seeds)",
  x_label = "REPS updates (0: the prior, standing still)",
  y_label = "log10 of the median final offset (m): -2 is 1 cm", series = median_series }
stp.plot{ path = out .. "/fig12_lambda", title = "lambda of the vx policy over iterations",
  x_label = "iteration", y_label = "lambda", series = lambda_series }

-- Figs. 7-8: one REPS iteration on a batch from the noisy PD law.
local sample_cfg = stp.config()
sample_cfg.model, sample_cfg.realism, sample_cfg.seed = "ideal", "none", 1
local samples = stp.sample{ config = sample_cfg, count = 1500 }
for i, linear in ipairs({ false, true }) do
  local cfg = stp.config()
  cfg.model, cfg.learner.base, cfg.law_search = "ideal", "none", nil
  cfg.learner.squash, cfg.learner.linear, cfg.learner.scale_bounds = 1.0, linear, nil
  local policy, report = stp.reps(samples, { config = cfg })
  stp.plot_policy{ policy = policy, samples = samples, weights = report.weights, action = 1,
    path = out .. "/fig" .. (6 + i) .. "_policy_surface",
    title = "vx over (dx, vx), squashed kernel" .. (linear and " + linear part" or "") }
end

stp.write_json(out .. "/paper_figures.json", data)
print("figures and data in " .. out)
