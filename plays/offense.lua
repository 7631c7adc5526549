-- The ball in play: one attacker on the ball (it shoots, or passes when the shot is blocked), the
-- goalie, two defenders, a supporter open for a pass ahead of the ball, and one more robot
-- waiting further back on the other side.
local team = require("stp.team")

return {
  name = "offense",
  priority = 10,
  applicable = function(world) return world.game.state == "running" and world.ball ~= nil end,
  roles = function(world)
    -- Team frame: 1.5 m ahead of the ball, within 3.5 m of the centre line.
    local ahead = team.x(world, world.ball.x) + 1.5
    ahead = math.max(-3.5, math.min(3.5, ahead))
    local away = world.ball.y > 0 and -1.5 or 1.5
    return {
      { role = "goalie" },
      { role = "attacker" },
      { role = "defender", params = { offset = -0.3 } },
      { role = "defender", params = { offset = 0.3 } },
      { role = "supporter" },
      { role = "waiter", params = { at = team.at(world, ahead + 1.0, -away * 0.5) } },
    }
  end,
}
