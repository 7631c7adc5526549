-- What learning costs in robot time (docs/training.md, "Learning curves"): the shipped training
-- (configs/train.ron, or CONFIG) with the law search's mean law evaluated after every search
-- iteration, then the GP correction's iterations; return, median time and median offset on the
-- evaluation moves against the robot-seconds of experience spent so far (every robot's time on
-- the field: sampling, the candidates' moves, the evaluations). Figures (PNG and SVG) and the
-- data as JSON go to OUT_DIR (docs/figures/learning_curves for the docs).
--
--   stp run scripts/learning_curves.lua [OUT_DIR] [CONFIG] [ROBOT.ron] [REALISM]
local dir = stp.args[1] or "target/learning_curves"
local config = stp.config(stp.args[2])
if stp.args[3] then config.robot = stp.args[3] end
if stp.args[4] then config.realism = stp.args[4] end
assert(config.law_search, "the config has no law search")
config.law_search.evaluate_each = true

-- The policy is a by-product here; it goes to target/, not beside the figures.
local log, prior, search = stp.train{ config = config, out = "target/learning_curves/policy.ron" }

-- Each stage as points (robot minutes, figure); the correction starts where the search ended.
local stages = {
  { name = "law search (its mean law)", x = {}, ret = {}, time = {}, offset = {} },
  { name = "GP correction (the policy's mean)", x = {}, ret = {}, time = {}, offset = {} },
}
-- A search line's evaluation and a correction line carry the same figures by the same names.
local function add(s, robot_seconds, e)
  s.x[#s.x + 1] = robot_seconds / 60
  s.ret[#s.ret + 1] = e.eval_return
  s.time[#s.time + 1] = e.eval_median_time_s or 0 / 0
  s.offset[#s.offset + 1] = 1000 * e.eval_median_offset_m
end
for _, line in ipairs(search or {}) do add(stages[1], line.robot_seconds, line.evaluation) end
for _, line in ipairs(log) do add(stages[2], line.robot_seconds, line) end

local function series(key)
  local out = {}
  for _, s in ipairs(stages) do out[#out + 1] = { name = s.name, x = s.x, y = s[key] } end
  return out
end
local x_label = "robot minutes of experience (all robots, summed)"
stp.plot{ path = dir .. "/return", title = "Return on the evaluation moves", x_label = x_label,
  y_label = "mean return", series = series("ret") }
stp.plot{ path = dir .. "/median_time", title = "Median time to the target", x_label = x_label,
  y_label = "median time (s)", series = series("time") }
stp.plot{ path = dir .. "/median_offset", title = "Median final offset", x_label = x_label,
  y_label = "median offset (mm)", series = series("offset") }
stp.write_json(dir .. "/learning_curves.json", { search = search, correction = log, prior = prior,
  robot = config.robot, realism = config.realism })
local last = log[#log]
print(string.format("%d search and %d correction iterations, %.0f robot minutes; figures in %s",
  #(search or {}), #log, last.robot_seconds / 60, dir))
