-- Our free kick: the attacker takes it at once; the goalie in goal, two defenders, two robots
-- spread in our half.
local team = require("stp.team")

return {
  name = "free_kick_ours",
  priority = 40,
  applicable = function(world) return world.game.state == "free_kick_ours" end,
  roles = function(world)
    return {
      { role = "goalie" },
      { role = "attacker" },
      { role = "defender", params = { offset = -0.3 } },
      { role = "defender", params = { offset = 0.3 } },
      -- Team frame: +x towards the goal we attack.
      { role = "waiter", params = { at = team.at(world, -0.8, 1.8) } },
      { role = "waiter", params = { at = team.at(world, -0.8, -1.8) } },
    }
  end,
}
