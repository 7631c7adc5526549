-- Their penalty: the goalie on our goal line, everyone else at least 1 m behind the ball from
-- the kicker's side (further from our goal than the ball), until the ball is in play.
return {
  name = "penalty_theirs",
  priority = 45,
  applicable = function(world)
    return world.game.state == "penalty_theirs" and world.ball ~= nil
  end,
  roles = function(world)
    local side = world.our_side
    local facing = side > 0 and math.pi or 0.0
    local behind = world.ball.x - side * 1.3
    local function at(y) return { at = { x = behind, y = y, theta = facing }, skill = "stop" } end
    return {
      { role = "goalie" },
      { role = "waiter", params = at(1.0) },
      { role = "waiter", params = at(-1.0) },
      { role = "waiter", params = at(2.0) },
      { role = "waiter", params = at(-2.0) },
      { role = "waiter", params = at(0.0) },
    }
  end,
}
