-- A team of a goalkeeper alone, whatever the game: the opponent for shooting practice (and for
-- the full-circle test, which wants goals in two minutes). Its other robots are idle and stand
-- where they are (configs/team_keeper_only.ron).
return {
  name = "keeper_only",
  priority = 0,
  applicable = function(world) return true end,
  roles = function(world)
    return { { role = "goalie" } }
  end,
}
