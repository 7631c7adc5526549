-- Their penalty: the goalie on our goal line, everyone else at least 1 m behind the ball from
-- the kicker's side (further from our goal than the ball), until the ball is in play.
local team = require("stp.team")

return {
  name = "penalty_theirs",
  priority = 45,
  applicable = function(world)
    return world.game.state == "penalty_theirs" and world.ball ~= nil
  end,
  roles = function(world)
    -- Team frame: 1.3 m behind the ball from the kicker's side (towards the goal we attack).
    local behind = team.x(world, world.ball.x) + 1.3
    local function at(y) return { at = team.at(world, behind, y), skill = "stop" } end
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
