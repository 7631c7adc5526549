-- Robots that differ as real robots do (docs/training.md, "Robot variants"): on each variant,
-- wheels model, the variant's realism profile: pd_move, trajectory_move with the variant's
-- spec, the shipped gp_move, its base law alone, and gp_move retrained on the variant (the
-- shipped training config with the variant's robot and profile) and retrained with one
-- deceleration for all directions (law_search.per_direction = false); the same held-out moves
-- for all. The table goes to stdout, each variant's figures to OUT_DIR/NAME.json and its retrained
-- policies to OUT_DIR/NAME.ron and OUT_DIR/NAME-one-deceleration.ron (VARIANT names which
-- to run; all without).
--
--   stp run scripts/robot_variants.lua [MOVES] [OUT_DIR] [VARIANT ...]
local moves = tonumber(stp.args[1] or "200")
local dir = stp.args[2] or "target/variants"
local variants = {
  { name = "built-in", realism = "realistic" },
  { name = "heavy", robot = "configs/robots/heavy.ron", realism = "realistic" },
  { name = "slippery", robot = "configs/robots/slippery.ron", realism = "realistic" },
  { name = "slow_radio", robot = "configs/robots/slow_radio.ron", realism = "slow_radio" },
}
local wanted = {}
for i = 3, #stp.args do wanted[stp.args[i]] = true end

local function row_of(report, skill)
  for _, r in ipairs(report.results) do
    if r.skill == skill then return r end
  end
end

local rows = {}
for _, v in ipairs(variants) do
  if next(wanted) == nil or wanted[v.name] then
    local common = { moves = moves, robot = v.robot, realism = v.realism, models = { "wheels" },
      matches = 0 }
    local function compare(extra)
      local t = {}
      for k, x in pairs(common) do t[k] = x end
      for k, x in pairs(extra) do t[k] = x end
      return stp.compare(t)
    end
    local shipped = compare{ skills = { "pd_move", "trajectory_move", "gp_move" } }
    local config = stp.config()
    config.robot, config.realism = v.robot, v.realism
    local out = dir .. "/" .. v.name .. ".ron"
    local log = stp.train{ config = config, out = out }
    local retrained = compare{ skills = { "gp_move" }, policy = out }
    -- Again with one deceleration for every direction (the shipped config searches it per
    -- direction, law_search.per_direction).
    config.law_search.per_direction = false
    local out_one = dir .. "/" .. v.name .. "-one-deceleration.ron"
    stp.train{ config = config, out = out_one }
    local one_deceleration = compare{ skills = { "gp_move" }, policy = out_one }
    local entry = { variant = v.name, robot = v.robot, realism = v.realism, moves = moves,
      training_iterations = #log }
    for _, pair in ipairs{ { "pd_move", shipped, "pd_move" },
        { "trajectory_move", shipped, "trajectory_move" }, { "gp_move shipped", shipped, "gp_move" },
        { "base_law shipped", shipped, "base_law" }, { "gp_move retrained", retrained, "gp_move" },
        { "base_law retrained", retrained, "base_law" },
        { "gp_move one deceleration", one_deceleration, "gp_move" },
        { "base_law one deceleration", one_deceleration, "base_law" } } do
      local r = row_of(pair[2], pair[3])
      entry[pair[1]] = r and { median_time_s = r.median_time_s, median_offset_m = r.median_offset_m,
        failures = r.failures, p95_time_s = r.p95_time_s } or nil
    end
    rows[#rows + 1] = entry
    stp.write_json(dir .. "/" .. v.name .. ".json", entry)
  end
end

local columns = { "pd_move", "trajectory_move", "gp_move shipped", "base_law shipped",
  "gp_move retrained", "base_law retrained", "gp_move one deceleration",
  "base_law one deceleration" }
print("\nmedian time s / median offset mm / failures, " .. moves .. " moves each")
print("| variant | " .. table.concat(columns, " | ") .. " |")
print("|---" .. string.rep("|---", #columns) .. "|")
for _, e in ipairs(rows) do
  local cells = {}
  for _, c in ipairs(columns) do
    local r = e[c]
    cells[#cells + 1] = r and string.format("%s / %.1f / %d",
      r.median_time_s and string.format("%.2f", r.median_time_s) or "-",
      1000 * r.median_offset_m, r.failures) or "-"
  end
  print("| " .. e.variant .. " | " .. table.concat(cells, " | ") .. " |")
end
