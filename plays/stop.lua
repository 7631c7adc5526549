-- STOP and their ball placement: a formation in our half, moved with the `stop` skill (at most
-- 1.5 m/s, 0.5 m from the ball), the goalie in goal. The restarts have plays of their own.
local formation = require("lib.formation")

-- Team frame: +x towards the goal we attack.
local spots = {
  { x = -3.0, y = 1.0 }, { x = -3.0, y = -1.0 }, { x = -1.8, y = 0.0 },
  { x = -1.2, y = 1.8 }, { x = -1.2, y = -1.8 },
}

return {
  name = "stop",
  priority = 50,
  applicable = function(world)
    local s = world.game.state
    return s == "stop" or s == "ball_placement_theirs"
  end,
  roles = function(world)
    return formation.append({ { role = "goalie" } }, formation.waiters(world, spots, "stop"))
  end,
}
