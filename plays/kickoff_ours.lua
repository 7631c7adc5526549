-- Our kickoff or free kick: the attacker goes to the ball and kicks as soon as the referee lets
-- it (the skill approaches in PREPARE_KICKOFF too, kicking only takes the ball when it gets
-- there); the goalie in goal, two defenders, the rest spread in our half.
return {
  name = "restart_ours",
  priority = 40,
  applicable = function(world)
    local s = world.game.state
    return s == "kickoff_ours" or s == "free_kick_ours"
  end,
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
