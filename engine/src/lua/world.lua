-- Builds the plays' world table from the flat list of values `lua_world.rs` hands over: one call
-- per frame instead of a crossing into Rust for every field (table constructors with constant
-- keys are the cheapest way Lua has to fill a table). The layout is `lua_world.rs`'s, in order:
-- time, frame, color, our_side; the ball (seen, x, y, vx, vy); the game (state, command,
-- our_score, their_score, our_goalie, designated x, y, time_left); the field (length, width,
-- goal_width, penalty_area_depth, penalty_area_width, center_circle_radius); the counts of our
-- robots and theirs; then eight values per robot (id x y theta vx vy omega visible), ours first.
local HEADER = 25

local function robots(d, first, count)
  local list = {}
  for i = 0, count - 1 do
    local k = first + 8 * i
    list[i + 1] = {
      id = d[k], x = d[k + 1], y = d[k + 2], theta = d[k + 3],
      vx = d[k + 4], vy = d[k + 5], omega = d[k + 6], visible = d[k + 7],
    }
  end
  return list
end

return function(...)
  local d = { ... }
  local ours, theirs = d[24], d[25]
  local world = {
    time = d[1], frame = d[2], color = d[3], our_side = d[4],
    ours = robots(d, HEADER + 1, ours),
    theirs = robots(d, HEADER + 1 + 8 * ours, theirs),
    game = {
      state = d[10], command = d[11], our_score = d[12], their_score = d[13],
      our_goalie = d[14], designated = { x = d[15], y = d[16] }, time_left = d[17],
    },
    field = {
      length = d[18], width = d[19], goal_width = d[20], penalty_area_depth = d[21],
      penalty_area_width = d[22], center_circle_radius = d[23],
    },
  }
  if d[5] then
    world.ball = { x = d[6], y = d[7], vx = d[8], vy = d[9] }
  end
  return world
end
