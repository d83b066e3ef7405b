demonstrations:
  - id: r1
    file: ../../../../data/cmu/115/115_60.bvh
    window: auto
    group: straight
  - id: s1
    file: ../../../../data/cmu/115/115_01.bvh
    window: auto
    group: bent
