# @package _global_
# The paper's sizes: every original, every fold.
profile:
  name: full
