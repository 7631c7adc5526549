-- Preparing our kickoff: the kicker waits behind the ball on our side, the others in our half
-- outside the centre circle. At NORMAL_START the game counts as running and `offense` takes
-- over, whose attacker takes the kick.
return {
  name = "kickoff_ours",
  priority = 40,
  applicable = function(world) return world.game.state == "kickoff_ours" end,
  roles = function(world)
    local side = world.our_side
    local facing = side > 0 and math.pi or 0.0
    local spot = function(x, y) return { at = { x = side * x, y = y, theta = facing } } end
    return {
      { role = "goalie" },
      { role = "waiter", params = spot(0.2, 0.0) },
      { role = "defender", params = { offset = -0.3 } },
      { role = "defender", params = { offset = 0.3 } },
      { role = "waiter", params = spot(0.8, 1.8) },
      { role = "waiter", params = spot(0.8, -1.8) },
    }
  end,
}
