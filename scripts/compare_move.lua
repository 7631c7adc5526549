-- The move comparison (what `stp compare` does): pd_move, trajectory_move and gp_move on the
-- same held-out start/target pairs in `ideal` and in `wheels` + `realistic`, then matches with
-- one team on pd_move and the other on gp_move (same playbook, colours swapped).
--
--   stp run scripts/compare_move.lua [MOVES] [MATCH_SEEDS] [MINUTES] [OUT.json]
-- Left out, each is `stp compare`'s default (200 moves, 10 seeds: 20 matches of 3 minutes).
local function number(i)
  return stp.args[i] and tonumber(stp.args[i])
end
local moves, seeds, minutes = number(1), number(2), number(3)
local out = stp.args[4] or "target/compare-move.json"

local report = stp.compare{ moves = moves, matches = seeds, minutes = minutes }

-- The goals of the learned move, read off the report.
local by = {}
for _, r in ipairs(report.results) do by[r.profile .. "/" .. r.skill] = r end
local gp, pd = by["wheels_realistic/gp_move"], by["wheels_realistic/pd_move"]
if gp and pd then
  print(string.format("wheels+realistic: gp_move median offset %.2f mm (pd_move %.2f), median time %.2f s (pd_move %.2f), %.2f x the bound",
    gp.median_offset_m * 1000, pd.median_offset_m * 1000, gp.median_time_s or -1,
    pd.median_time_s or -1, gp.median_time_ratio_to_bound or -1))
end
stp.write_json(out, report)
print("report: " .. out)
