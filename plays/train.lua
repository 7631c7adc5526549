-- Training the learned move: every robot runs `policy_trainer`. Applies only when the team was
-- started for training (`world.vars.mode == "train"`: `stp run scripts/train_move.lua`, the
-- training field of `stp.training_field`), so it never shows up in a game.
return {
  name = "train",
  priority = 1000,
  applicable = function(world) return world.vars.mode == "train" end,
  roles = function(world)
    local seed = tonumber(world.vars.seed or "0") or 0
    local roles = {}
    for i, r in ipairs(world.ours) do
      roles[i] = {
        role = "policy_trainer",
        params = {
          seed = seed * 100 + r.id,
          reset_probability = tonumber(world.vars.reset_probability or "0.02"),
          sample_period_s = tonumber(world.vars.sample_period_s or "0.04"),
          exploration = tonumber(world.vars.exploration or "1.0"),
        },
      }
    end
    return roles
  end,
}
