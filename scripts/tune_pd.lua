-- Tunes pd_move for the wheeled robot by grid search: every combination of gains below drives
-- the same seeded random moves (0.1-8 m, any headings) on the `wheels` model; the winner has
-- no failure and the lowest median time to reach 2 cm / 2 degrees and stay there.
--   stp run scripts/tune_pd.lua [MOVES] [OUT.json]     (defaults: 40 moves, tune-pd.json)
-- The winner goes into configs/pd.ron by hand (the file says which run chose it).
local moves = tonumber(stp.args[1]) or 40
local out = stp.args[2] or "tune-pd.json"

local base = {
  kp_xy = 3.0, kd_xy = 0.25, kp_theta = 4.0, kd_theta = 0.1,
  max_speed = 2.2, max_acceleration = 2.55, max_angular_speed = 6.0, max_angular_acceleration = 30.0,
  position_tolerance = 0.02, angle_tolerance = 0.035, settle_speed = 0.1,
}

local function with(changes)
  local g = {}
  for k, v in pairs(base) do g[k] = v end
  for k, v in pairs(changes) do g[k] = v end
  return g
end

local results = {}
local best
print(string.format("%6s %6s %6s %6s %6s | %8s %8s %7s %6s", "kp", "kd", "kp_th", "v_max", "a_max",
  "median_s", "p95_s", "ratio", "fails"))
for _, kp in ipairs({ 2.0, 3.0, 4.0 }) do
  for _, kd in ipairs({ 0.1, 0.3 }) do
    for _, kp_theta in ipairs({ 4.0, 6.0 }) do
      for _, v_max in ipairs({ 2.2, 3.0 }) do
        for _, a_max in ipairs({ 2.55, 3.0 }) do
          local gains = with{ kp_xy = kp, kd_xy = kd, kp_theta = kp_theta, max_speed = v_max, max_acceleration = a_max }
          local r = stp.move_trials{ skill = "pd_move", model = "wheels", realism = "none", count = moves, seed = 11,
            params = { gains = gains } }
          local row = { gains = gains, median_time_s = r.median_time_s, p95_time_s = r.p95_time_s,
            median_time_ratio_to_bound = r.median_time_ratio_to_bound, failures = r.failures,
            median_offset_m = r.median_offset_m }
          results[#results + 1] = row
          print(string.format("%6.2f %6.2f %6.2f %6.2f %6.2f | %8.2f %8.2f %7.2f %6d", kp, kd, kp_theta, v_max, a_max,
            r.median_time_s or -1, r.p95_time_s or -1, r.median_time_ratio_to_bound or -1, r.failures))
          if r.failures == 0 and r.median_time_s and (best == nil or r.median_time_s < best.median_time_s) then
            best = row
          end
        end
      end
    end
  end
end
stp.write_json(out, { moves = moves, seed = 11, results = results, best = best })
if best then
  local g = best.gains
  print(string.format("best: kp_xy %.2f, kd_xy %.2f, kp_theta %.2f, max_speed %.2f, max_acceleration %.2f: median %.2f s",
    g.kp_xy, g.kd_xy, g.kp_theta, g.max_speed, g.max_acceleration, best.median_time_s))
else
  print("no combination reached every target")
end
print("results: " .. out)
