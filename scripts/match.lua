-- Plays one match per seed and reports: stp run scripts/match.lua [MINUTES] [SEEDS] [OUT.json]
-- (defaults: 2 minutes, seeds 1-3, results in match-results.json).
local minutes = tonumber(stp.args[1]) or 2
local seeds = tonumber(stp.args[2]) or 3
local out = stp.args[3] or "match-results.json"

local results = {}
print(string.format("%-5s %7s %7s %6s %6s %9s", "seed", "yellow", "blue", "kicks", "outs", "wall (s)"))
for seed = 1, seeds do
  local report = stp.match{ minutes = minutes, seed = seed, model = "wheels", realism = "realistic" }
  results[#results + 1] = report
  print(string.format("%-5d %7d %7d %6d %6d %9.1f", seed, report.yellow.score, report.blue.score,
    report.kicks, report.balls_out, report.wall_seconds))
end
stp.write_json(out, results)
print("results: " .. out)
