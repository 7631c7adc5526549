-- Preparing our kickoff: the kicker waits behind the ball on our side, the others in our half
-- outside the centre circle. At NORMAL_START the game counts as running and `offense` takes
-- over, whose attacker takes the kick.
local team = require("stp.team")

return {
  name = "kickoff_ours",
  priority = 40,
  applicable = function(world) return world.game.state == "kickoff_ours" end,
  roles = function(world)
    -- Team frame: +x towards the goal we attack.
    local spot = function(x, y) return { at = team.at(world, x, y) } end
    return {
      { role = "goalie" },
      { role = "waiter", params = spot(-0.2, 0.0) },
      { role = "defender", params = { offset = -0.3 } },
      { role = "defender", params = { offset = 0.3 } },
      { role = "waiter", params = spot(-0.8, 1.8) },
      { role = "waiter", params = spot(-0.8, -1.8) },
    }
  end,
}
