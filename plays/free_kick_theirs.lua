-- Their free kick: a wall of two robots on the line from the ball to our goal, the required
-- distance from the ball, the goalie and two defenders behind it, one robot marking the most
-- advanced opponent in our half.
local team = require("stp.team")

-- The opponent marked last frame (its id) stays marked unless another comes this much closer
-- to our goal (m): two opponents level with each other would swap the marker every frame.
local MARK_HYSTERESIS = 0.3
local marked_id = nil
-- Where the ball lay for the kick: once it rolls faster than this (m/s) the kick is taken and
-- the wall holds where it stood, instead of chasing the ball until the referee says so. A spot
-- from an earlier free kick (not last frame's) is forgotten.
local TAKEN_SPEED = 0.5
local kick_spot, spot_time = nil, nil

return {
  name = "free_kick_theirs",
  priority = 45,
  applicable = function(world)
    return world.game.state == "free_kick_theirs" and world.ball ~= nil
  end,
  roles = function(world)
    local b = world.ball
    local fresh = spot_time == nil or world.time - spot_time > 0.1
    if fresh or math.sqrt(b.vx * b.vx + b.vy * b.vy) < TAKEN_SPEED then
      kick_spot = { x = b.x, y = b.y }
    end
    spot_time = world.time
    local ball = kick_spot
    local gx = team.our_goal(world).x
    local dx, dy = gx - ball.x, -ball.y
    local d = math.sqrt(dx * dx + dy * dy)
    if d < 1e-6 then dx, dy, d = -team.forward(world), 0.0, 1.0 end
    local ux, uy = dx / d, dy / d
    -- 0.5 m from the ball by the rules, plus a robot radius and some margin.
    local wall = 0.75
    local face = math.atan(-uy, -ux)
    local function wall_spot(sideways)
      return {
        at = { x = ball.x + ux * wall - uy * sideways, y = ball.y + uy * wall + ux * sideways, theta = face },
        skill = "stop",
      }
    end
    -- Mark the opponent closest to our goal (not the one at the ball).
    local mark, kept = nil, nil
    for _, r in ipairs(world.theirs) do
      local to_ball = math.sqrt((r.x - ball.x) ^ 2 + (r.y - ball.y) ^ 2)
      if to_ball > 1.0 then
        if mark == nil or math.abs(r.x - gx) < math.abs(mark.x - gx) then mark = r end
        if r.id == marked_id then kept = r end
      end
    end
    if kept ~= nil and math.abs(kept.x - gx) < math.abs(mark.x - gx) + MARK_HYSTERESIS then
      mark = kept
    end
    marked_id = mark and mark.id
    local marker
    if mark ~= nil then
      local mx, my = gx - mark.x, -mark.y
      local md = math.max(math.sqrt(mx * mx + my * my), 1e-6)
      marker = { at = { x = mark.x + mx / md * 0.4, y = mark.y + my / md * 0.4, theta = face }, skill = "stop" }
    else
      marker = { at = { x = team.x(world, -1.5), y = 0.0, theta = face }, skill = "stop" }
    end
    return {
      { role = "goalie" },
      { role = "waiter", params = wall_spot(-0.1) },
      { role = "waiter", params = wall_spot(0.1) },
      { role = "defender", params = { offset = -0.3 } },
      { role = "defender", params = { offset = 0.3 } },
      { role = "waiter", params = marker },
    }
  end,
}
