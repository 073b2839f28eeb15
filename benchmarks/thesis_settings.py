"""
The thesis's State PCAC options where the class defaults differ from them (Table 1, ``hyperparams/thesis``):
one actor, no observation or return standardisation, no warm-up, a constant actor learning rate. The studies that
reproduce thesis experiments build their models with these.
"""

THESIS_PCAC_OPTIONS = dict(n_actors=1, normalize_obs=False, warmup_episodes=0, normalize_targets=False, learning_rate=1e-4)
