# The paper's small lab maze with 12 obstacles (Figs. 8, 9 and 12).
# The paper does not publish its layout; this one is made to be plausible: start in the
# south-west corner, goal in the north-east corner, obstacles spread so that the shortest
# path winds. Shortest path: 14 moves (Manhattan distance 10).
name: lab-6x6-12
cell_size_in: 6
map: |
  #..#.G
  ....#.
  #.#.#.
  ..#...
  #.##..
  S..#.#
