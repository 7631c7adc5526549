-- The ball in play: one attacker on the ball (it shoots, or passes when the shot is blocked), the
-- goalie, two defenders, a supporter open for a pass ahead of the ball, and one more robot
-- waiting further back on the other side.
local team = require("stp.team")

-- The waiter keeps to the side away from the ball, and changes sides only once the ball is this
-- far over the middle (m; the supporter role's figure): a ball rolling along the middle would
-- send it across every frame.
local SIDE_HYSTERESIS = 0.4
local away = 1.5

return {
  name = "offense",
  priority = 10,
  applicable = function(world) return world.game.state == "running" and world.ball ~= nil end,
  roles = function(world)
    -- Team frame: 1.5 m ahead of the ball, within 3.5 m of the centre line.
    local ahead = team.x(world, world.ball.x) + 1.5
    ahead = math.max(-3.5, math.min(3.5, ahead))
    if world.ball.y * away > SIDE_HYSTERESIS then away = -away end
    local wait_at = team.at(world, ahead + 1.0, -away * 0.5)
    -- For stp view: the line the supporter is sent to, and the waiter's spot.
    local line_x = team.x(world, ahead)
    local half_width = world.field.width / 2
    vis.line{ from = { line_x, -half_width }, to = { line_x, half_width }, layer = "play",
              colour = "#ffffff50", key = "offense.ahead" }
    vis.circle{ at = wait_at, radius = 0.15, layer = "play", colour = "grey", key = "offense.waiter" }
    return {
      { role = "goalie" },
      { role = "attacker" },
      { role = "defender", params = { offset = -0.3 } },
      { role = "defender", params = { offset = 0.3 } },
      { role = "supporter" },
      { role = "waiter", params = { at = wait_at } },
    }
  end,
}
