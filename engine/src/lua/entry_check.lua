-- Checks one role entry before serde reads it: only the keys `role` and `params`, tables nested
-- at most MAX_DEPTH deep, at most MAX_VALUES values in all (walked with a stack of its own, so a
-- deep table cannot overflow Rust's). Returns nil, or why the entry is refused. Runs in Lua:
-- one call per entry instead of a crossing into Rust per value.
local MAX_DEPTH, MAX_VALUES = ...
return function(entry)
  for k in next, entry do
    if k ~= "role" and k ~= "params" then
      return "unknown key " .. tostring(k) .. " (an entry has `role` and `params`)"
    end
  end
  local stack, depths, values = { entry }, { 1 }, 0
  while #stack > 0 do
    local t, depth = stack[#stack], depths[#depths]
    stack[#stack], depths[#depths] = nil, nil
    for _, v in next, t do
      values = values + 1
      if values > MAX_VALUES then
        return "more than " .. MAX_VALUES .. " values in one role entry"
      end
      if type(v) == "table" then
        if depth >= MAX_DEPTH then
          return "tables nested more than " .. MAX_DEPTH .. " deep in one role entry"
        end
        stack[#stack + 1], depths[#depths + 1] = v, depth + 1
      end
    end
  end
  return nil
end
