-- The fallback play: every robot to a spot of a formation in our own half, facing the other
-- goal. Applicable in every game state, at the lowest priority, so any other play that applies
-- takes over.
local spots = {
  { x = 4.2, y = 0.0 },   -- in front of our goal
  { x = 3.0, y = 1.0 },
  { x = 3.0, y = -1.0 },
  { x = 1.8, y = 0.0 },
  { x = 1.2, y = 1.8 },
  { x = 1.2, y = -1.8 },
}

return {
  name = "formation",
  priority = -100,
  applicable = function(world) return true end,
  roles = function(world)
    -- our_side is +1 when we defend the goal at positive x.
    local side = world.our_side
    local facing = side > 0 and math.pi or 0.0
    local roles = {}
    for i, spot in ipairs(spots) do
      roles[i] = { role = "waiter", params = { at = { x = side * spot.x, y = spot.y, theta = facing } } }
    end
    return roles
  end,
}
