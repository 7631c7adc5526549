-- Our penalty, before NORMAL_START: the kicker just behind the ball facing their goal, the
-- others at least 1 m behind the ball (towards our goal). At NORMAL_START the game is
-- "running" and `offense` takes over: its attacker shoots.
return {
  name = "penalty_ours",
  priority = 45,
  applicable = function(world)
    return world.game.state == "penalty_ours" and world.ball ~= nil
  end,
  roles = function(world)
    local side = world.our_side
    local facing = side > 0 and math.pi or 0.0
    local ball = world.ball
    local behind = ball.x + side * 1.3
    local function at(x, y) return { at = { x = x, y = y, theta = facing }, skill = "stop" } end
    return {
      { role = "goalie" },
      -- The kicker with the team's move skill: `stop` would keep it 0.5 m off the ball.
      { role = "waiter", params = { at = { x = ball.x + side * 0.25, y = ball.y, theta = facing } } },
      { role = "waiter", params = at(behind, 1.0) },
      { role = "waiter", params = at(behind, -1.0) },
      { role = "waiter", params = at(behind, 2.0) },
      { role = "waiter", params = at(behind, -2.0) },
    }
  end,
}
