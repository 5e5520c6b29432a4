"""The robot pipeline (reserved): observe, plan, validate the plan in simulation, and only then
execute it on a robot adapter from :mod:`dexgrasp_env.robots`. Empty until that pipeline lands."""
