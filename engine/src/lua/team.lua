-- stp.team: the team's own frame for plays, so that no play computes `world.our_side * ...`
-- by hand. In it +x points at the goal we attack and y is the field's y (a mirror of the field
-- frame in x for the team that attacks negative x); headings are counter-clockwise from +x.
--
--   local team = require("stp.team")
--   team.at(world, -4.2, 0.0)        -- a pose 4.2 m behind the centre line, facing their goal
--   team.x(world, world.ball.x)      -- a field x seen in the team frame
local M = {}

-- +1 when we attack the goal at positive x, -1 otherwise.
function M.forward(world)
  return -world.our_side
end

-- A team-frame x on the field (and back: the mirror is its own inverse).
function M.x(world, x)
  return -world.our_side * x
end

-- A team-frame heading on the field (and back).
function M.heading(world, theta)
  if world.our_side > 0 then return math.pi - theta end
  return theta
end

-- A pose given in the team frame, as a field-frame pose table; `theta` defaults to facing the
-- goal we attack.
function M.at(world, x, y, theta)
  return { x = M.x(world, x), y = y, theta = M.heading(world, theta or 0.0) }
end

-- The centre of the goal we attack and of the one we defend, field frame.
function M.their_goal(world)
  return { x = M.x(world, world.field.length / 2), y = 0.0 }
end

function M.our_goal(world)
  return { x = M.x(world, -world.field.length / 2), y = 0.0 }
end

return M
