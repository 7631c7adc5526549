-- HALT (and time-outs): nobody moves. With no roles every robot runs the idle skill (halt).
return {
  name = "halt",
  priority = 100,
  applicable = function(world)
    local s = world.game.state
    return s == "halt" or s == "timeout"
  end,
  roles = function(world) return {} end,
}
