"""Procedural shape families (watertight trimesh solids resting on the table z = 0): primitives
(:mod:`.basic`), solids of revolution (:mod:`.revolved`), unions (:mod:`.composite`) and the
remaining families (:mod:`.extra`); :mod:`dexgrasp_env.objects.builders` names them."""
