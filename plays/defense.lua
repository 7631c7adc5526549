-- The ball in play in our half with an opponent nearer to it than any of ours: three
-- defenders between ball and goal, the attacker still going for the ball to clear it, a
-- supporter open for the clearance.
local team = require("stp.team")
local nearest = require("lib.formation").nearest

return {
  name = "defense",
  priority = 20,
  applicable = function(world)
    if world.game.state ~= "running" or world.ball == nil then return false end
    local ball = world.ball
    local in_our_half = team.x(world, ball.x) < -0.5
    return in_our_half and nearest(world.theirs, ball) + 0.2 < nearest(world.ours, ball)
  end,
  roles = function(world)
    return {
      { role = "goalie" },
      { role = "attacker" },
      { role = "defender", params = { offset = 0.0 } },
      { role = "defender", params = { offset = -0.45 } },
      { role = "defender", params = { offset = 0.45 } },
      { role = "supporter" },
    }
  end,
}
