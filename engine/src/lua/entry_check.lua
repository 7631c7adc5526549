-- Checks one role entry before serde reads it: only the keys `role` and `params`, tables nested
-- at most MAX_DEPTH deep (a cyclic table is refused by the same limit), at most MAX_VALUES
-- values in all. Returns nil, or why the entry is refused. Runs in Lua: one call per entry
-- instead of a crossing into Rust per value; the recursion is Lua's own (no C stack) and at
-- most MAX_DEPTH deep.
local MAX_DEPTH, MAX_VALUES = ...
local next, type, tostring = next, type, tostring
local TOO_MANY = "more than " .. MAX_VALUES .. " values in one role entry"
local TOO_DEEP = "tables nested more than " .. MAX_DEPTH .. " deep in one role entry"

-- The count of values after walking `t` (at `depth`), or nil and why not.
local function walk(t, depth, values)
  for _, v in next, t do
    values = values + 1
    if values > MAX_VALUES then
      return nil, TOO_MANY
    end
    if type(v) == "table" then
      if depth >= MAX_DEPTH then
        return nil, TOO_DEEP
      end
      local why
      values, why = walk(v, depth + 1, values)
      if not values then
        return nil, why
      end
    end
  end
  return values
end

return function(entry)
  for k in next, entry do
    if k ~= "role" and k ~= "params" then
      return "unknown key " .. tostring(k) .. " (an entry has `role` and `params`)"
    end
  end
  local values, why = walk(entry, 1, 0)
  if not values then
    return why
  end
  return nil
end
