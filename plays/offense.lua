-- The ball in play: one attacker on the ball (it shoots, or passes when the shot is blocked), the
-- goalie, two defenders, a supporter open for a pass ahead of the ball, and one more robot
-- waiting further back on the other side.
return {
  name = "offense",
  priority = 10,
  applicable = function(world) return world.game.state == "running" and world.ball ~= nil end,
  roles = function(world)
    local side = world.our_side
    local facing = side > 0 and math.pi or 0.0
    local ahead = world.ball.x - side * 1.5
    ahead = math.max(-3.5, math.min(3.5, ahead))
    local away = world.ball.y > 0 and -1.5 or 1.5
    return {
      { role = "goalie" },
      { role = "attacker" },
      { role = "defender", params = { offset = -0.3 } },
      { role = "defender", params = { offset = 0.3 } },
      { role = "supporter" },
      { role = "waiter", params = { at = { x = ahead - side * 1.0, y = -away * 0.5, theta = facing } } },
    }
  end,
}
