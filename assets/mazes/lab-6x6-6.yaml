# The paper's small lab maze with 6 obstacles (Figs. 8-10 and 12).
# The paper does not publish its layout; this one is made to be plausible: start in the
# south-west corner, goal in the north-east corner, obstacles placed so that no
# north-and-east-only path exists. Shortest path: 12 moves (Manhattan distance 10).
name: lab-6x6-6
cell_size_in: 6
map: |
  ....#G
  ...#..
  ....#.
  ..#...
  ..#...
  S.#...
