-- STOP and their ball placement: a formation in our half, moved with the `stop` skill (at most
-- 1.5 m/s, 0.5 m from the ball), the goalie in goal. The restarts have plays of their own.
local spots = {
  { x = 3.0, y = 1.0 }, { x = 3.0, y = -1.0 }, { x = 1.8, y = 0.0 },
  { x = 1.2, y = 1.8 }, { x = 1.2, y = -1.8 },
}

return {
  name = "stop",
  priority = 50,
  applicable = function(world)
    local s = world.game.state
    return s == "stop" or s == "ball_placement_theirs"
  end,
  roles = function(world)
    local side = world.our_side
    local facing = side > 0 and math.pi or 0.0
    local roles = { { role = "goalie" } }
    for i, spot in ipairs(spots) do
      roles[i + 1] = {
        role = "waiter",
        params = { at = { x = side * spot.x, y = spot.y, theta = facing }, skill = "stop" },
      }
    end
    return roles
  end,
}
