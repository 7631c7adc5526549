-- Helpers of the pass-then-shoot example: where the pass goes and when it has arrived.
local team = require("stp.team")

local M = {}

-- Where the receiver waits: ahead on the side away from the ball, in the team frame
-- (2 m past the centre line, 1.2 m from the middle), as a field-frame point.
function M.receiving_spot(world)
  local y = (world.ball ~= nil and world.ball.y > 0) and -1.2 or 1.2
  return { x = team.x(world, 2.0), y = y }
end

-- The pass has arrived: the ball within `radius` m of `spot` and slower than 1 m/s (received,
-- not rolling past).
function M.arrived(world, spot, radius)
  local b = world.ball
  if b == nil then return false end
  local near = math.sqrt((b.x - spot.x) ^ 2 + (b.y - spot.y) ^ 2) < (radius or 0.6)
  return near and math.sqrt(b.vx ^ 2 + b.vy ^ 2) < 1.0
end

return M
