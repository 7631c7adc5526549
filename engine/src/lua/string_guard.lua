-- Guards the string functions that do all their work inside one C call, where the instruction
-- hook (the plays' time and memory limit) cannot stop them: a pattern whose backtracking could
-- run for hours (n^k steps for k repetition items over n characters) and a string.rep of
-- gigabytes are refused before they start.
local MAX_PATTERN_STEPS, MAX_REP_BYTES = ...
local string, error, tostring, tonumber, type = string, error, tostring, tonumber, type
local find, match, gmatch, gsub, rep = string.find, string.match, string.gmatch, string.gsub, string.rep

local function check(s, p, plain)
  if plain or type(p) ~= "string" then
    return
  end
  local subject = #tostring(s)
  -- Every repetition item (an escaped one too: a cautious count) can backtrack over the subject.
  local _, repetitions = gsub(p, "[%*%+%-%?]", "")
  if repetitions > 0 and subject ^ repetitions > MAX_PATTERN_STEPS then
    error(("a string pattern with %d repetitions over %d characters could run for hours")
      :format(repetitions, subject), 3)
  end
end

string.find = function(s, p, init, plain)
  check(s, p, plain)
  return find(s, p, init, plain)
end
string.match = function(s, p, init)
  check(s, p, false)
  return match(s, p, init)
end
string.gmatch = function(s, p, init)
  check(s, p, false)
  return gmatch(s, p, init)
end
string.gsub = function(s, p, r, n)
  check(s, p, false)
  return gsub(s, p, r, n)
end
string.rep = function(s, n, sep)
  local size = (#tostring(s) + #tostring(sep or "")) * (tonumber(n) or 0)
  if size > MAX_REP_BYTES then
    error(("string.rep of %.0f bytes (at most %d)"):format(size, MAX_REP_BYTES), 2)
  end
  return rep(s, n, sep)
end
