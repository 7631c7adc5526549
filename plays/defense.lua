-- The ball in play in our half with an opponent nearer to it than any of ours: three
-- defenders between ball and goal, the attacker still going for the ball to clear it, a
-- supporter open for the clearance.
local function nearest(robots, ball)
  local best = math.huge
  for _, r in ipairs(robots) do
    local d = math.sqrt((r.x - ball.x) ^ 2 + (r.y - ball.y) ^ 2)
    if d < best then best = d end
  end
  return best
end

return {
  name = "defense",
  priority = 20,
  applicable = function(world)
    if world.game.state ~= "running" or world.ball == nil then return false end
    local ball = world.ball
    local in_our_half = ball.x * world.our_side > 0.5
    return in_our_half and nearest(world.theirs, ball) + 0.2 < nearest(world.ours, ball)
  end,
  roles = function(world)
    return {
      { role = "goalie" },
      { role = "attacker" },
      { role = "defender", params = { offset = 0.0 } },
      { role = "defender", params = { offset = -0.45 } },
      { role = "defender", params = { offset = 0.45 } },
      { role = "supporter" },
    }
  end,
}
