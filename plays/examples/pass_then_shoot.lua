-- Pass, then shoot: the robot nearest the ball passes to a team-mate waiting ahead on the other
-- side, which then shoots at their goal. A play with two phases: the phase lives in this file's
-- locals (the file runs once) and `enter` starts it afresh whenever the play is chosen.
local team = require("stp.team")
local passing = require("lib.passing")

local phase = "pass"
-- The receiving spot is fixed when the pass starts, so the receiver does not chase the ball.
local spot = nil

return {
  name = "pass_then_shoot",
  priority = 10,
  applicable = function(world) return world.game.state == "running" and world.ball ~= nil end,
  enter = function(world)
    phase = "pass"
    spot = passing.receiving_spot(world)
  end,
  roles = function(world)
    if phase == "pass" and passing.arrived(world, spot) then
      phase = "shoot"
    end
    if phase == "pass" then
      return {
        { role = "kicker", params = { target = { spot.x, spot.y }, speed = 2.0 } },
        { role = "receiver", params = { at = { spot.x, spot.y } } },
      }
    end
    local goal = team.their_goal(world)
    return {
      { role = "kicker", params = { target = { goal.x, 0.25 }, speed = 5.5 } },
      { role = "waiter", params = { at = team.at(world, -1.0, 0.0) } },
    }
  end,
}
