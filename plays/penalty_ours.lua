-- Our penalty, before NORMAL_START: the kicker just behind the ball facing their goal, the
-- others at least 1 m behind the ball (towards our goal). At NORMAL_START the game is
-- "running" and `offense` takes over: its attacker shoots.
local team = require("stp.team")

return {
  name = "penalty_ours",
  priority = 45,
  applicable = function(world)
    return world.game.state == "penalty_ours" and world.ball ~= nil
  end,
  roles = function(world)
    local ball = world.ball
    -- Team frame: the others 1.3 m behind the ball.
    local bx = team.x(world, ball.x)
    local behind = bx - 1.3
    local function at(x, y) return { at = team.at(world, x, y), skill = "stop" } end
    return {
      { role = "goalie" },
      -- The kicker with the team's move skill: `stop` would keep it 0.5 m off the ball.
      { role = "waiter", params = { at = team.at(world, bx - 0.25, ball.y) } },
      { role = "waiter", params = at(behind, 1.0) },
      { role = "waiter", params = at(behind, -1.0) },
      { role = "waiter", params = at(behind, 2.0) },
      { role = "waiter", params = at(behind, -2.0) },
    }
  end,
}
