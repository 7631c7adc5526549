-- Training the learned move (the training field's playbook, apart from the game's): every
-- robot runs `policy_trainer`. The training field hands its settings in as numbers in
-- `world.vars` (`stp run scripts/train_move.lua`, `stp.training_field`).
return {
  name = "train",
  applicable = function(world) return true end,
  roles = function(world)
    local vars = world.vars
    -- Seeds are integers; vars are numbers.
    local seed = math.tointeger(vars.seed or 0) or 0
    local roles = {}
    for i, r in ipairs(world.ours) do
      roles[i] = {
        role = "policy_trainer",
        params = {
          seed = seed * 100 + r.id,
          reset_probability = vars.reset_probability,
          sample_period_s = vars.sample_period_s,
          exploration = vars.exploration,
        },
      }
    end
    return roles
  end,
}
