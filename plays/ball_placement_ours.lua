-- Our ball placement: the nearest robot dribbles the ball to the designated spot; the others
-- keep the STOP rules in our half.
local formation = require("lib.formation")

-- Team frame: +x towards the goal we attack.
local spots = {
  { x = -3.0, y = 1.0 }, { x = -3.0, y = -1.0 }, { x = -1.8, y = 0.0 }, { x = -1.2, y = 1.8 },
}

return {
  name = "ball_placement_ours",
  priority = 55,
  applicable = function(world)
    return world.game.state == "ball_placement_ours" and world.ball ~= nil
  end,
  roles = function(world)
    local roles = { { role = "goalie" }, { role = "ball_placer" } }
    return formation.append(roles, formation.waiters(world, spots, "stop"))
  end,
}
