-- Our ball placement: the nearest robot dribbles the ball to the designated spot; the others
-- keep the STOP rules in our half.
local spots = {
  { x = 3.0, y = 1.0 }, { x = 3.0, y = -1.0 }, { x = 1.8, y = 0.0 }, { x = 1.2, y = 1.8 },
}

return {
  name = "ball_placement_ours",
  priority = 55,
  applicable = function(world)
    return world.game.state == "ball_placement_ours" and world.ball ~= nil
  end,
  roles = function(world)
    local side = world.our_side
    local facing = side > 0 and math.pi or 0.0
    local roles = { { role = "goalie" }, { role = "ball_placer" } }
    for _, spot in ipairs(spots) do
      roles[#roles + 1] = {
        role = "waiter",
        params = { at = { x = side * spot.x, y = spot.y, theta = facing }, skill = "stop" },
      }
    end
    return roles
  end,
}
