-- The fallback play: every robot to a spot of a formation in our own half, facing the other
-- goal. Applicable in every game state, at the lowest priority, so any other play that applies
-- takes over.
local formation = require("lib.formation")

-- Team frame: +x towards the goal we attack.
local spots = {
  { x = -4.2, y = 0.0 },   -- in front of our goal
  { x = -3.0, y = 1.0 },
  { x = -3.0, y = -1.0 },
  { x = -1.8, y = 0.0 },
  { x = -1.2, y = 1.8 },
  { x = -1.2, y = -1.8 },
}

return {
  name = "formation",
  priority = -100,
  applicable = function(world) return true end,
  roles = function(world) return formation.waiters(world, spots) end,
}
