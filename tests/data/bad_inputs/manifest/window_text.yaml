demonstrations:
  - id: r1
    file: ../../../../data/cmu/115/115_06.bvh
    window: soon
    group: straight
  - id: s1
    file: ../../../../data/cmu/115/115_01.bvh
    window: auto
    group: bent
