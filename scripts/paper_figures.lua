-- The paper's experiments (section 5) on the `ideal` model, as PNG and SVG figures plus the
-- data behind them (JSON):
--   fig10: mean evaluation reward over iterations for the squared-exponential and the squashed
--          kernel, each with and without the linear part (mean over the seeds);
--   fig11: final offset per configuration with 95 % intervals (over seeds and rollouts);
--   fig12: lambda over iterations;
--   fig7 / fig8: the policy's vx over (dx, vx) with the samples as circles sized by weight,
--          squashed kernel without and with the linear part.
-- As in the paper the GPs model the actions themselves (base = "none") and only lambda is chosen
-- by the marginal likelihood (scale_bounds = false: the kernel scale stays fixed). The first
-- batch comes from the policy's prior, which knows
-- nothing: zero mean, deviations 1 m/s and 2 rad/s (a start from the noisy PD law leaves REPS
-- only the GP's fitting error to lose: the return then stays flat or falls). Iteration 0 of the
-- figures is that prior (standing still); iteration k the policy after k REPS updates.
-- The GPs are fitted with the advantage weights (learn/src/advantage.rs): with the dual's own
-- weights (eq. 9) the policies without the linear part stay at standing still; the fifth series
-- shows that. Exploration: twice the GP's deviation, every iteration.
--
--   stp run scripts/paper_figures.lua [SEEDS] [ITERATIONS] [OUT_DIR]
local seeds = tonumber(stp.args[1] or "6")
local iterations = tonumber(stp.args[2] or "8")
local out = stp.args[3] or "target/figures"

local configs = {
  { name = "exp-quad", squash = false, linear = false },
  { name = "exp-quad + linear", squash = false, linear = true },
  { name = "squashed", squash = 1.0, linear = false },
  { name = "squashed + linear", squash = 1.0, linear = true },
  { name = "squashed, weights of eq. 9", squash = 1.0, linear = false, weighting = "joint" },
}

local function mean(t)
  local s = 0
  for _, v in ipairs(t) do s = s + v end
  return s / math.max(#t, 1)
end

local function ci95(t)
  local m, n = mean(t), #t
  if n < 2 then return 0 end
  local s = 0
  for _, v in ipairs(t) do s = s + (v - m) ^ 2 end
  return 1.96 * math.sqrt(s / (n - 1) / n)
end

local data = { seeds = seeds, iterations = iterations, configs = {} }
local reward_series, lambda_series, offset_bars = {}, {}, {}
for _, c in ipairs(configs) do
  local rewards, lambdas, offsets = {}, {}, {}
  for k = 0, iterations do rewards[k], lambdas[k] = {}, {} end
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
    local log, prior = stp.train{ config = cfg }
    rewards[0][#rewards[0] + 1] = prior.mean_return
    for k, line in ipairs(log) do
      rewards[k][#rewards[k] + 1] = line.eval_return
      lambdas[k][#lambdas[k] + 1] = line.lambda[1]
    end
    offsets[#offsets + 1] = log[#log].eval_mean_offset_m
    print(string.format("%s, seed %d: return %.2f (standing still) -> %.2f -> %.2f, final offset %.4f m",
      c.name, seed, prior.mean_return, log[1].eval_return, log[#log].eval_return,
      log[#log].eval_mean_offset_m))
  end
  local xs, ys, es, ls = {}, {}, {}, {}
  for k = 0, iterations do
    xs[k + 1], ys[k + 1], es[k + 1] = k, mean(rewards[k]), ci95(rewards[k])
  end
  for k = 1, iterations do
    ls[k] = mean(lambdas[k])
  end
  reward_series[#reward_series + 1] = { name = c.name, x = xs, y = ys, err = es }
  local lx = {}
  for k = 1, iterations do lx[k] = k end
  lambda_series[#lambda_series + 1] = { name = c.name, x = lx, y = ls }
  offset_bars[#offset_bars + 1] = { name = c.name, y = mean(offsets), err = ci95(offsets) }
  data.configs[#data.configs + 1] = {
    name = c.name, weighting = c.weighting or "advantage", iterations_x = xs,
    mean_return = ys, return_ci95 = es, mean_lambda_vx = ls,
    final_offsets_m = offsets,
  }
end

stp.plot{ path = out .. "/fig10_reward", title = "Evaluation reward over iterations (ideal model)",
  x_label = "REPS updates (0: the prior, standing still)", y_label = "mean return of 50 rollouts",
  series = reward_series }
stp.plot{ kind = "bars", path = out .. "/fig11_final_offset", title = "Final offset (95 % interval over seeds)",
  y_label = "final offset (m)", series = offset_bars }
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
