-- How fast can the wheeled robot go to a target? trajectory_move plans with the firmware's
-- limits (3 m/s, 3 m/s^2) by default, which the wheeled model does not follow (it overshoots and
-- corrects); this tries lower planning limits on held-out moves in `wheels` + `realistic` and
-- prints time, the ratio to the time-optimal bound, offset and overshoot for each.
--
--   stp run scripts/tune_trajectory.lua [MOVES] [OUT.json]
local moves = tonumber(stp.args[1] or "200")
local out = stp.args[2] or "target/tune-trajectory.json"
local rows = {}
for _, a in ipairs({ 3.0, 2.5, 2.0, 1.5 }) do
  for _, v in ipairs({ 3.0, 2.5 }) do
    local limits = { max_speed = v, max_acceleration = a, max_angular_speed = 8,
      max_angular_acceleration = 40, position_tolerance = 0.02, angle_tolerance = 0.035,
      settle_speed = 0.1 }
    local r = stp.move_trials{ skill = "trajectory_move", model = "wheels", realism = "realistic",
      count = moves, seed = 7, params = { limits = limits } }
    r.moves = nil
    r.max_acceleration, r.max_speed = a, v
    rows[#rows + 1] = r
    print(string.format("acceleration %.1f m/s^2, speed %.1f m/s: median %.2f s, %.2f x bound, offset %.1f mm, overshoot %.0f mm, %d failures",
      a, v, r.median_time_s or -1, r.median_time_ratio_to_bound or -1,
      r.median_offset_m * 1000, r.median_overshoot_m * 1000, r.failures))
  end
end
stp.write_json(out, rows)
print("results: " .. out)
