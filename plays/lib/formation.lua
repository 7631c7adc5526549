-- Helpers shared by the shipped plays: waiters on spots given in the team frame (`stp.team`:
-- +x towards the goal we attack), and the distance from a point to the nearest of some robots.
local team = require("stp.team")

local M = {}

-- A waiter role for each spot (`{ x, y }`, team frame), facing the goal we attack; `skill`
-- (e.g. "stop") is optional.
function M.waiters(world, spots, skill)
  local roles = {}
  for i, spot in ipairs(spots) do
    roles[i] = { role = "waiter", params = { at = team.at(world, spot.x, spot.y), skill = skill } }
  end
  return roles
end

-- Appends every entry of `more` to `roles`; returns `roles`.
function M.append(roles, more)
  for _, r in ipairs(more) do roles[#roles + 1] = r end
  return roles
end

-- The distance from `point` to the nearest of `robots` (math.huge when there are none).
function M.nearest(robots, point)
  local best = math.huge
  for _, r in ipairs(robots) do
    local d = math.sqrt((r.x - point.x) ^ 2 + (r.y - point.y) ^ 2)
    if d < best then best = d end
  end
  return best
end

return M
