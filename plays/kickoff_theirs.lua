-- Their kickoff: everyone in our half and outside the centre circle until the ball is in play;
-- the goalie in goal, two defenders, three robots ready to close down the kick.
local team = require("stp.team")

return {
  name = "kickoff_theirs",
  priority = 45,
  applicable = function(world) return world.game.state == "kickoff_theirs" end,
  roles = function(world)
    -- Outside the circle with a margin for a robot's radius and the tracker's noise.
    local r = world.field.center_circle_radius + 0.25
    -- Team frame: +x towards the goal we attack.
    local function at(x, y) return { at = team.at(world, x, y) } end
    return {
      { role = "goalie" },
      { role = "defender", params = { offset = -0.3 } },
      { role = "defender", params = { offset = 0.3 } },
      { role = "waiter", params = at(-r, 0.0) },
      { role = "waiter", params = at(-0.3, 1.4) },
      { role = "waiter", params = at(-0.3, -1.4) },
    }
  end,
}
