-- Our free kick: the attacker takes it at once; the goalie in goal, two defenders, two robots
-- spread in our half.
return {
  name = "free_kick_ours",
  priority = 40,
  applicable = function(world) return world.game.state == "free_kick_ours" end,
  roles = function(world)
    local side = world.our_side
    local facing = side > 0 and math.pi or 0.0
    return {
      { role = "goalie" },
      { role = "attacker" },
      { role = "defender", params = { offset = -0.3 } },
      { role = "defender", params = { offset = 0.3 } },
      { role = "waiter", params = { at = { x = side * 0.8, y = 1.8, theta = facing } } },
      { role = "waiter", params = { at = { x = side * 0.8, y = -1.8, theta = facing } } },
    }
  end,
}
