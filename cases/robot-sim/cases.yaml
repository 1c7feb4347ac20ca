name: robot-sim
cases:
- id: push/r1/cube-1
  label: push
  initial: push/r1/cube-1-initial.jpg
  final: push/r1/cube-1-final.jpg
  trajectory: push/r1/cube-1-trajectory.csv
  group: r1
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: true
- id: push/r1/cube-2
  label: push
  initial: push/r1/cube-2-initial.jpg
  final: push/r1/cube-2-final.jpg
  trajectory: push/r1/cube-2-trajectory.csv
  group: r1
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: false
- id: push/r1/cube-3
  label: push
  initial: push/r1/cube-3-initial.jpg
  final: push/r1/cube-3-final.jpg
  trajectory: push/r1/cube-3-trajectory.csv
  group: r1
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: false
- id: push/r1/bar-1
  label: push
  initial: push/r1/bar-1-initial.jpg
  final: push/r1/bar-1-final.jpg
  trajectory: push/r1/bar-1-trajectory.csv
  group: r1
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: true
- id: push/r1/bar-2
  label: push
  initial: push/r1/bar-2-initial.jpg
  final: push/r1/bar-2-final.jpg
  trajectory: push/r1/bar-2-trajectory.csv
  group: r1
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: true
- id: push/r1/bar-3
  label: push
  initial: push/r1/bar-3-initial.jpg
  final: push/r1/bar-3-final.jpg
  trajectory: push/r1/bar-3-trajectory.csv
  group: r1
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: true
- id: push/r1/duck-1
  label: push
  initial: push/r1/duck-1-initial.jpg
  final: push/r1/duck-1-final.jpg
  trajectory: push/r1/duck-1-trajectory.csv
  group: r1
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: false
- id: push/r1/duck-2
  label: push
  initial: push/r1/duck-2-initial.jpg
  final: push/r1/duck-2-final.jpg
  trajectory: push/r1/duck-2-trajectory.csv
  group: r1
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: false
- id: push/r1/duck-3
  label: push
  initial: push/r1/duck-3-initial.jpg
  final: push/r1/duck-3-final.jpg
  trajectory: push/r1/duck-3-trajectory.csv
  group: r1
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: true
- id: rotate/r1/cube-1
  label: rotate
  initial: rotate/r1/cube-1-initial.jpg
  final: rotate/r1/cube-1-final.jpg
  trajectory: rotate/r1/cube-1-trajectory.csv
  group: r1
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: false
- id: rotate/r1/cube-2
  label: rotate
  initial: rotate/r1/cube-2-initial.jpg
  final: rotate/r1/cube-2-final.jpg
  trajectory: rotate/r1/cube-2-trajectory.csv
  group: r1
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: true
- id: rotate/r1/cube-3
  label: rotate
  initial: rotate/r1/cube-3-initial.jpg
  final: rotate/r1/cube-3-final.jpg
  trajectory: rotate/r1/cube-3-trajectory.csv
  group: r1
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: false
- id: rotate/r1/bar-1
  label: rotate
  initial: rotate/r1/bar-1-initial.jpg
  final: rotate/r1/bar-1-final.jpg
  trajectory: rotate/r1/bar-1-trajectory.csv
  group: r1
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: false
- id: rotate/r1/bar-2
  label: rotate
  initial: rotate/r1/bar-2-initial.jpg
  final: rotate/r1/bar-2-final.jpg
  trajectory: rotate/r1/bar-2-trajectory.csv
  group: r1
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: false
- id: rotate/r1/bar-3
  label: rotate
  initial: rotate/r1/bar-3-initial.jpg
  final: rotate/r1/bar-3-final.jpg
  trajectory: rotate/r1/bar-3-trajectory.csv
  group: r1
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: false
- id: rotate/r1/duck-1
  label: rotate
  initial: rotate/r1/duck-1-initial.jpg
  final: rotate/r1/duck-1-final.jpg
  trajectory: rotate/r1/duck-1-trajectory.csv
  group: r1
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: false
- id: rotate/r1/duck-2
  label: rotate
  initial: rotate/r1/duck-2-initial.jpg
  final: rotate/r1/duck-2-final.jpg
  trajectory: rotate/r1/duck-2-trajectory.csv
  group: r1
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: false
- id: rotate/r1/duck-3
  label: rotate
  initial: rotate/r1/duck-3-initial.jpg
  final: rotate/r1/duck-3-final.jpg
  trajectory: rotate/r1/duck-3-trajectory.csv
  group: r1
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: false
- id: stack/r1/cube-1
  label: stack
  initial: stack/r1/cube-1-initial.jpg
  final: stack/r1/cube-1-final.jpg
  trajectory: stack/r1/cube-1-trajectory.csv
  group: r1
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: true
- id: stack/r1/cube-2
  label: stack
  initial: stack/r1/cube-2-initial.jpg
  final: stack/r1/cube-2-final.jpg
  trajectory: stack/r1/cube-2-trajectory.csv
  group: r1
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: false
- id: stack/r1/cube-3
  label: stack
  initial: stack/r1/cube-3-initial.jpg
  final: stack/r1/cube-3-final.jpg
  trajectory: stack/r1/cube-3-trajectory.csv
  group: r1
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: true
- id: stack/r1/bar-1
  label: stack
  initial: stack/r1/bar-1-initial.jpg
  final: stack/r1/bar-1-final.jpg
  trajectory: stack/r1/bar-1-trajectory.csv
  group: r1
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: true
- id: stack/r1/bar-2
  label: stack
  initial: stack/r1/bar-2-initial.jpg
  final: stack/r1/bar-2-final.jpg
  trajectory: stack/r1/bar-2-trajectory.csv
  group: r1
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: false
- id: stack/r1/bar-3
  label: stack
  initial: stack/r1/bar-3-initial.jpg
  final: stack/r1/bar-3-final.jpg
  trajectory: stack/r1/bar-3-trajectory.csv
  group: r1
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: true
- id: stack/r1/duck-1
  label: stack
  initial: stack/r1/duck-1-initial.jpg
  final: stack/r1/duck-1-final.jpg
  trajectory: stack/r1/duck-1-trajectory.csv
  group: r1
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: false
- id: stack/r1/duck-2
  label: stack
  initial: stack/r1/duck-2-initial.jpg
  final: stack/r1/duck-2-final.jpg
  trajectory: stack/r1/duck-2-trajectory.csv
  group: r1
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: false
- id: stack/r1/duck-3
  label: stack
  initial: stack/r1/duck-3-initial.jpg
  final: stack/r1/duck-3-final.jpg
  trajectory: stack/r1/duck-3-trajectory.csv
  group: r1
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 3
  complete: false
  arm_initial: false
  arm_final: false
- id: place-in-tray/r1/cube-1
  label: place-in-tray
  initial: place-in-tray/r1/cube-1-initial.jpg
  final: place-in-tray/r1/cube-1-final.jpg
  trajectory: place-in-tray/r1/cube-1-trajectory.csv
  group: r1
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: false
- id: place-in-tray/r1/cube-2
  label: place-in-tray
  initial: place-in-tray/r1/cube-2-initial.jpg
  final: place-in-tray/r1/cube-2-final.jpg
  trajectory: place-in-tray/r1/cube-2-trajectory.csv
  group: r1
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: false
- id: place-in-tray/r1/cube-3
  label: place-in-tray
  initial: place-in-tray/r1/cube-3-initial.jpg
  final: place-in-tray/r1/cube-3-final.jpg
  trajectory: place-in-tray/r1/cube-3-trajectory.csv
  group: r1
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: false
- id: place-in-tray/r1/bar-1
  label: place-in-tray
  initial: place-in-tray/r1/bar-1-initial.jpg
  final: place-in-tray/r1/bar-1-final.jpg
  trajectory: place-in-tray/r1/bar-1-trajectory.csv
  group: r1
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: false
- id: place-in-tray/r1/bar-2
  label: place-in-tray
  initial: place-in-tray/r1/bar-2-initial.jpg
  final: place-in-tray/r1/bar-2-final.jpg
  trajectory: place-in-tray/r1/bar-2-trajectory.csv
  group: r1
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: false
- id: place-in-tray/r1/bar-3
  label: place-in-tray
  initial: place-in-tray/r1/bar-3-initial.jpg
  final: place-in-tray/r1/bar-3-final.jpg
  trajectory: place-in-tray/r1/bar-3-trajectory.csv
  group: r1
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: true
- id: place-in-tray/r1/duck-1
  label: place-in-tray
  initial: place-in-tray/r1/duck-1-initial.jpg
  final: place-in-tray/r1/duck-1-final.jpg
  trajectory: place-in-tray/r1/duck-1-trajectory.csv
  group: r1
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: false
- id: place-in-tray/r1/duck-2
  label: place-in-tray
  initial: place-in-tray/r1/duck-2-initial.jpg
  final: place-in-tray/r1/duck-2-final.jpg
  trajectory: place-in-tray/r1/duck-2-trajectory.csv
  group: r1
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: false
- id: place-in-tray/r1/duck-3
  label: place-in-tray
  initial: place-in-tray/r1/duck-3-initial.jpg
  final: place-in-tray/r1/duck-3-final.jpg
  trajectory: place-in-tray/r1/duck-3-trajectory.csv
  group: r1
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: true
- id: push/r2/cube-1
  label: push
  initial: push/r2/cube-1-initial.jpg
  final: push/r2/cube-1-final.jpg
  trajectory: push/r2/cube-1-trajectory.csv
  group: r2
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: false
- id: push/r2/cube-2
  label: push
  initial: push/r2/cube-2-initial.jpg
  final: push/r2/cube-2-final.jpg
  trajectory: push/r2/cube-2-trajectory.csv
  group: r2
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: false
- id: push/r2/cube-3
  label: push
  initial: push/r2/cube-3-initial.jpg
  final: push/r2/cube-3-final.jpg
  trajectory: push/r2/cube-3-trajectory.csv
  group: r2
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: false
- id: push/r2/bar-1
  label: push
  initial: push/r2/bar-1-initial.jpg
  final: push/r2/bar-1-final.jpg
  trajectory: push/r2/bar-1-trajectory.csv
  group: r2
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: false
- id: push/r2/bar-2
  label: push
  initial: push/r2/bar-2-initial.jpg
  final: push/r2/bar-2-final.jpg
  trajectory: push/r2/bar-2-trajectory.csv
  group: r2
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: true
- id: push/r2/bar-3
  label: push
  initial: push/r2/bar-3-initial.jpg
  final: push/r2/bar-3-final.jpg
  trajectory: push/r2/bar-3-trajectory.csv
  group: r2
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: true
- id: push/r2/duck-1
  label: push
  initial: push/r2/duck-1-initial.jpg
  final: push/r2/duck-1-final.jpg
  trajectory: push/r2/duck-1-trajectory.csv
  group: r2
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: false
- id: push/r2/duck-2
  label: push
  initial: push/r2/duck-2-initial.jpg
  final: push/r2/duck-2-final.jpg
  trajectory: push/r2/duck-2-trajectory.csv
  group: r2
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: false
- id: push/r2/duck-3
  label: push
  initial: push/r2/duck-3-initial.jpg
  final: push/r2/duck-3-final.jpg
  trajectory: push/r2/duck-3-trajectory.csv
  group: r2
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: false
- id: rotate/r2/cube-1
  label: rotate
  initial: rotate/r2/cube-1-initial.jpg
  final: rotate/r2/cube-1-final.jpg
  trajectory: rotate/r2/cube-1-trajectory.csv
  group: r2
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: false
- id: rotate/r2/cube-2
  label: rotate
  initial: rotate/r2/cube-2-initial.jpg
  final: rotate/r2/cube-2-final.jpg
  trajectory: rotate/r2/cube-2-trajectory.csv
  group: r2
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: false
- id: rotate/r2/cube-3
  label: rotate
  initial: rotate/r2/cube-3-initial.jpg
  final: rotate/r2/cube-3-final.jpg
  trajectory: rotate/r2/cube-3-trajectory.csv
  group: r2
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: false
- id: rotate/r2/bar-1
  label: rotate
  initial: rotate/r2/bar-1-initial.jpg
  final: rotate/r2/bar-1-final.jpg
  trajectory: rotate/r2/bar-1-trajectory.csv
  group: r2
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: true
- id: rotate/r2/bar-2
  label: rotate
  initial: rotate/r2/bar-2-initial.jpg
  final: rotate/r2/bar-2-final.jpg
  trajectory: rotate/r2/bar-2-trajectory.csv
  group: r2
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: false
- id: rotate/r2/bar-3
  label: rotate
  initial: rotate/r2/bar-3-initial.jpg
  final: rotate/r2/bar-3-final.jpg
  trajectory: rotate/r2/bar-3-trajectory.csv
  group: r2
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: false
- id: rotate/r2/duck-1
  label: rotate
  initial: rotate/r2/duck-1-initial.jpg
  final: rotate/r2/duck-1-final.jpg
  trajectory: rotate/r2/duck-1-trajectory.csv
  group: r2
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: true
- id: rotate/r2/duck-2
  label: rotate
  initial: rotate/r2/duck-2-initial.jpg
  final: rotate/r2/duck-2-final.jpg
  trajectory: rotate/r2/duck-2-trajectory.csv
  group: r2
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: false
- id: rotate/r2/duck-3
  label: rotate
  initial: rotate/r2/duck-3-initial.jpg
  final: rotate/r2/duck-3-final.jpg
  trajectory: rotate/r2/duck-3-trajectory.csv
  group: r2
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: false
- id: stack/r2/cube-1
  label: stack
  initial: stack/r2/cube-1-initial.jpg
  final: stack/r2/cube-1-final.jpg
  trajectory: stack/r2/cube-1-trajectory.csv
  group: r2
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: false
- id: stack/r2/cube-2
  label: stack
  initial: stack/r2/cube-2-initial.jpg
  final: stack/r2/cube-2-final.jpg
  trajectory: stack/r2/cube-2-trajectory.csv
  group: r2
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: false
- id: stack/r2/cube-3
  label: stack
  initial: stack/r2/cube-3-initial.jpg
  final: stack/r2/cube-3-final.jpg
  trajectory: stack/r2/cube-3-trajectory.csv
  group: r2
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: true
- id: stack/r2/bar-1
  label: stack
  initial: stack/r2/bar-1-initial.jpg
  final: stack/r2/bar-1-final.jpg
  trajectory: stack/r2/bar-1-trajectory.csv
  group: r2
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: false
- id: stack/r2/bar-2
  label: stack
  initial: stack/r2/bar-2-initial.jpg
  final: stack/r2/bar-2-final.jpg
  trajectory: stack/r2/bar-2-trajectory.csv
  group: r2
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: true
- id: stack/r2/bar-3
  label: stack
  initial: stack/r2/bar-3-initial.jpg
  final: stack/r2/bar-3-final.jpg
  trajectory: stack/r2/bar-3-trajectory.csv
  group: r2
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: true
- id: stack/r2/duck-1
  label: stack
  initial: stack/r2/duck-1-initial.jpg
  final: stack/r2/duck-1-final.jpg
  trajectory: stack/r2/duck-1-trajectory.csv
  group: r2
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: false
- id: stack/r2/duck-2
  label: stack
  initial: stack/r2/duck-2-initial.jpg
  final: stack/r2/duck-2-final.jpg
  trajectory: stack/r2/duck-2-trajectory.csv
  group: r2
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 2
  complete: false
  arm_initial: false
  arm_final: false
- id: stack/r2/duck-3
  label: stack
  initial: stack/r2/duck-3-initial.jpg
  final: stack/r2/duck-3-final.jpg
  trajectory: stack/r2/duck-3-trajectory.csv
  group: r2
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 3
  complete: false
  arm_initial: false
  arm_final: true
- id: place-in-tray/r2/cube-1
  label: place-in-tray
  initial: place-in-tray/r2/cube-1-initial.jpg
  final: place-in-tray/r2/cube-1-final.jpg
  trajectory: place-in-tray/r2/cube-1-trajectory.csv
  group: r2
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: false
- id: place-in-tray/r2/cube-2
  label: place-in-tray
  initial: place-in-tray/r2/cube-2-initial.jpg
  final: place-in-tray/r2/cube-2-final.jpg
  trajectory: place-in-tray/r2/cube-2-trajectory.csv
  group: r2
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: true
- id: place-in-tray/r2/cube-3
  label: place-in-tray
  initial: place-in-tray/r2/cube-3-initial.jpg
  final: place-in-tray/r2/cube-3-final.jpg
  trajectory: place-in-tray/r2/cube-3-trajectory.csv
  group: r2
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: true
- id: place-in-tray/r2/bar-1
  label: place-in-tray
  initial: place-in-tray/r2/bar-1-initial.jpg
  final: place-in-tray/r2/bar-1-final.jpg
  trajectory: place-in-tray/r2/bar-1-trajectory.csv
  group: r2
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: false
- id: place-in-tray/r2/bar-2
  label: place-in-tray
  initial: place-in-tray/r2/bar-2-initial.jpg
  final: place-in-tray/r2/bar-2-final.jpg
  trajectory: place-in-tray/r2/bar-2-trajectory.csv
  group: r2
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: true
- id: place-in-tray/r2/bar-3
  label: place-in-tray
  initial: place-in-tray/r2/bar-3-initial.jpg
  final: place-in-tray/r2/bar-3-final.jpg
  trajectory: place-in-tray/r2/bar-3-trajectory.csv
  group: r2
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: false
- id: place-in-tray/r2/duck-1
  label: place-in-tray
  initial: place-in-tray/r2/duck-1-initial.jpg
  final: place-in-tray/r2/duck-1-final.jpg
  trajectory: place-in-tray/r2/duck-1-trajectory.csv
  group: r2
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: false
- id: place-in-tray/r2/duck-2
  label: place-in-tray
  initial: place-in-tray/r2/duck-2-initial.jpg
  final: place-in-tray/r2/duck-2-final.jpg
  trajectory: place-in-tray/r2/duck-2-trajectory.csv
  group: r2
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: false
- id: place-in-tray/r2/duck-3
  label: place-in-tray
  initial: place-in-tray/r2/duck-3-initial.jpg
  final: place-in-tray/r2/duck-3-final.jpg
  trajectory: place-in-tray/r2/duck-3-trajectory.csv
  group: r2
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: false
- id: push/r3/cube-1
  label: push
  initial: push/r3/cube-1-initial.jpg
  final: push/r3/cube-1-final.jpg
  trajectory: push/r3/cube-1-trajectory.csv
  group: r3
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: false
- id: push/r3/cube-2
  label: push
  initial: push/r3/cube-2-initial.jpg
  final: push/r3/cube-2-final.jpg
  trajectory: push/r3/cube-2-trajectory.csv
  group: r3
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: false
- id: push/r3/cube-3
  label: push
  initial: push/r3/cube-3-initial.jpg
  final: push/r3/cube-3-final.jpg
  trajectory: push/r3/cube-3-trajectory.csv
  group: r3
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: true
- id: push/r3/bar-1
  label: push
  initial: push/r3/bar-1-initial.jpg
  final: push/r3/bar-1-final.jpg
  trajectory: push/r3/bar-1-trajectory.csv
  group: r3
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: true
- id: push/r3/bar-2
  label: push
  initial: push/r3/bar-2-initial.jpg
  final: push/r3/bar-2-final.jpg
  trajectory: push/r3/bar-2-trajectory.csv
  group: r3
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: false
- id: push/r3/bar-3
  label: push
  initial: push/r3/bar-3-initial.jpg
  final: push/r3/bar-3-final.jpg
  trajectory: push/r3/bar-3-trajectory.csv
  group: r3
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: false
- id: push/r3/duck-1
  label: push
  initial: push/r3/duck-1-initial.jpg
  final: push/r3/duck-1-final.jpg
  trajectory: push/r3/duck-1-trajectory.csv
  group: r3
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: true
- id: push/r3/duck-2
  label: push
  initial: push/r3/duck-2-initial.jpg
  final: push/r3/duck-2-final.jpg
  trajectory: push/r3/duck-2-trajectory.csv
  group: r3
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: false
- id: push/r3/duck-3
  label: push
  initial: push/r3/duck-3-initial.jpg
  final: push/r3/duck-3-final.jpg
  trajectory: push/r3/duck-3-trajectory.csv
  group: r3
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: false
- id: rotate/r3/cube-1
  label: rotate
  initial: rotate/r3/cube-1-initial.jpg
  final: rotate/r3/cube-1-final.jpg
  trajectory: rotate/r3/cube-1-trajectory.csv
  group: r3
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: true
- id: rotate/r3/cube-2
  label: rotate
  initial: rotate/r3/cube-2-initial.jpg
  final: rotate/r3/cube-2-final.jpg
  trajectory: rotate/r3/cube-2-trajectory.csv
  group: r3
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: false
- id: rotate/r3/cube-3
  label: rotate
  initial: rotate/r3/cube-3-initial.jpg
  final: rotate/r3/cube-3-final.jpg
  trajectory: rotate/r3/cube-3-trajectory.csv
  group: r3
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: false
- id: rotate/r3/bar-1
  label: rotate
  initial: rotate/r3/bar-1-initial.jpg
  final: rotate/r3/bar-1-final.jpg
  trajectory: rotate/r3/bar-1-trajectory.csv
  group: r3
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: false
- id: rotate/r3/bar-2
  label: rotate
  initial: rotate/r3/bar-2-initial.jpg
  final: rotate/r3/bar-2-final.jpg
  trajectory: rotate/r3/bar-2-trajectory.csv
  group: r3
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: false
- id: rotate/r3/bar-3
  label: rotate
  initial: rotate/r3/bar-3-initial.jpg
  final: rotate/r3/bar-3-final.jpg
  trajectory: rotate/r3/bar-3-trajectory.csv
  group: r3
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: true
- id: rotate/r3/duck-1
  label: rotate
  initial: rotate/r3/duck-1-initial.jpg
  final: rotate/r3/duck-1-final.jpg
  trajectory: rotate/r3/duck-1-trajectory.csv
  group: r3
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: false
- id: rotate/r3/duck-2
  label: rotate
  initial: rotate/r3/duck-2-initial.jpg
  final: rotate/r3/duck-2-final.jpg
  trajectory: rotate/r3/duck-2-trajectory.csv
  group: r3
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: false
- id: rotate/r3/duck-3
  label: rotate
  initial: rotate/r3/duck-3-initial.jpg
  final: rotate/r3/duck-3-final.jpg
  trajectory: rotate/r3/duck-3-trajectory.csv
  group: r3
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: false
- id: stack/r3/cube-1
  label: stack
  initial: stack/r3/cube-1-initial.jpg
  final: stack/r3/cube-1-final.jpg
  trajectory: stack/r3/cube-1-trajectory.csv
  group: r3
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: true
- id: stack/r3/cube-2
  label: stack
  initial: stack/r3/cube-2-initial.jpg
  final: stack/r3/cube-2-final.jpg
  trajectory: stack/r3/cube-2-trajectory.csv
  group: r3
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: false
- id: stack/r3/cube-3
  label: stack
  initial: stack/r3/cube-3-initial.jpg
  final: stack/r3/cube-3-final.jpg
  trajectory: stack/r3/cube-3-trajectory.csv
  group: r3
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: false
- id: stack/r3/bar-1
  label: stack
  initial: stack/r3/bar-1-initial.jpg
  final: stack/r3/bar-1-final.jpg
  trajectory: stack/r3/bar-1-trajectory.csv
  group: r3
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: false
- id: stack/r3/bar-2
  label: stack
  initial: stack/r3/bar-2-initial.jpg
  final: stack/r3/bar-2-final.jpg
  trajectory: stack/r3/bar-2-trajectory.csv
  group: r3
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: true
- id: stack/r3/bar-3
  label: stack
  initial: stack/r3/bar-3-initial.jpg
  final: stack/r3/bar-3-final.jpg
  trajectory: stack/r3/bar-3-trajectory.csv
  group: r3
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: false
- id: stack/r3/duck-1
  label: stack
  initial: stack/r3/duck-1-initial.jpg
  final: stack/r3/duck-1-final.jpg
  trajectory: stack/r3/duck-1-trajectory.csv
  group: r3
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: true
- id: stack/r3/duck-2
  label: stack
  initial: stack/r3/duck-2-initial.jpg
  final: stack/r3/duck-2-final.jpg
  trajectory: stack/r3/duck-2-trajectory.csv
  group: r3
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 2
  complete: false
  arm_initial: false
  arm_final: true
- id: stack/r3/duck-3
  label: stack
  initial: stack/r3/duck-3-initial.jpg
  final: stack/r3/duck-3-final.jpg
  trajectory: stack/r3/duck-3-trajectory.csv
  group: r3
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: false
- id: place-in-tray/r3/cube-1
  label: place-in-tray
  initial: place-in-tray/r3/cube-1-initial.jpg
  final: place-in-tray/r3/cube-1-final.jpg
  trajectory: place-in-tray/r3/cube-1-trajectory.csv
  group: r3
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: false
- id: place-in-tray/r3/cube-2
  label: place-in-tray
  initial: place-in-tray/r3/cube-2-initial.jpg
  final: place-in-tray/r3/cube-2-final.jpg
  trajectory: place-in-tray/r3/cube-2-trajectory.csv
  group: r3
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: false
- id: place-in-tray/r3/cube-3
  label: place-in-tray
  initial: place-in-tray/r3/cube-3-initial.jpg
  final: place-in-tray/r3/cube-3-final.jpg
  trajectory: place-in-tray/r3/cube-3-trajectory.csv
  group: r3
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: true
- id: place-in-tray/r3/bar-1
  label: place-in-tray
  initial: place-in-tray/r3/bar-1-initial.jpg
  final: place-in-tray/r3/bar-1-final.jpg
  trajectory: place-in-tray/r3/bar-1-trajectory.csv
  group: r3
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: false
- id: place-in-tray/r3/bar-2
  label: place-in-tray
  initial: place-in-tray/r3/bar-2-initial.jpg
  final: place-in-tray/r3/bar-2-final.jpg
  trajectory: place-in-tray/r3/bar-2-trajectory.csv
  group: r3
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: false
- id: place-in-tray/r3/bar-3
  label: place-in-tray
  initial: place-in-tray/r3/bar-3-initial.jpg
  final: place-in-tray/r3/bar-3-final.jpg
  trajectory: place-in-tray/r3/bar-3-trajectory.csv
  group: r3
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: true
- id: place-in-tray/r3/duck-1
  label: place-in-tray
  initial: place-in-tray/r3/duck-1-initial.jpg
  final: place-in-tray/r3/duck-1-final.jpg
  trajectory: place-in-tray/r3/duck-1-trajectory.csv
  group: r3
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: false
- id: place-in-tray/r3/duck-2
  label: place-in-tray
  initial: place-in-tray/r3/duck-2-initial.jpg
  final: place-in-tray/r3/duck-2-final.jpg
  trajectory: place-in-tray/r3/duck-2-trajectory.csv
  group: r3
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: false
- id: place-in-tray/r3/duck-3
  label: place-in-tray
  initial: place-in-tray/r3/duck-3-initial.jpg
  final: place-in-tray/r3/duck-3-final.jpg
  trajectory: place-in-tray/r3/duck-3-trajectory.csv
  group: r3
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: false
- id: push/r4/cube-1
  label: push
  initial: push/r4/cube-1-initial.jpg
  final: push/r4/cube-1-final.jpg
  trajectory: push/r4/cube-1-trajectory.csv
  group: r4
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: false
- id: push/r4/cube-2
  label: push
  initial: push/r4/cube-2-initial.jpg
  final: push/r4/cube-2-final.jpg
  trajectory: push/r4/cube-2-trajectory.csv
  group: r4
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: false
- id: push/r4/cube-3
  label: push
  initial: push/r4/cube-3-initial.jpg
  final: push/r4/cube-3-final.jpg
  trajectory: push/r4/cube-3-trajectory.csv
  group: r4
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: false
- id: push/r4/bar-1
  label: push
  initial: push/r4/bar-1-initial.jpg
  final: push/r4/bar-1-final.jpg
  trajectory: push/r4/bar-1-trajectory.csv
  group: r4
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: true
- id: push/r4/bar-2
  label: push
  initial: push/r4/bar-2-initial.jpg
  final: push/r4/bar-2-final.jpg
  trajectory: push/r4/bar-2-trajectory.csv
  group: r4
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: false
- id: push/r4/bar-3
  label: push
  initial: push/r4/bar-3-initial.jpg
  final: push/r4/bar-3-final.jpg
  trajectory: push/r4/bar-3-trajectory.csv
  group: r4
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: false
- id: push/r4/duck-1
  label: push
  initial: push/r4/duck-1-initial.jpg
  final: push/r4/duck-1-final.jpg
  trajectory: push/r4/duck-1-trajectory.csv
  group: r4
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: true
- id: push/r4/duck-2
  label: push
  initial: push/r4/duck-2-initial.jpg
  final: push/r4/duck-2-final.jpg
  trajectory: push/r4/duck-2-trajectory.csv
  group: r4
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: false
- id: push/r4/duck-3
  label: push
  initial: push/r4/duck-3-initial.jpg
  final: push/r4/duck-3-final.jpg
  trajectory: push/r4/duck-3-trajectory.csv
  group: r4
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: false
- id: rotate/r4/cube-1
  label: rotate
  initial: rotate/r4/cube-1-initial.jpg
  final: rotate/r4/cube-1-final.jpg
  trajectory: rotate/r4/cube-1-trajectory.csv
  group: r4
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: false
- id: rotate/r4/cube-2
  label: rotate
  initial: rotate/r4/cube-2-initial.jpg
  final: rotate/r4/cube-2-final.jpg
  trajectory: rotate/r4/cube-2-trajectory.csv
  group: r4
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: false
- id: rotate/r4/cube-3
  label: rotate
  initial: rotate/r4/cube-3-initial.jpg
  final: rotate/r4/cube-3-final.jpg
  trajectory: rotate/r4/cube-3-trajectory.csv
  group: r4
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: false
- id: rotate/r4/bar-1
  label: rotate
  initial: rotate/r4/bar-1-initial.jpg
  final: rotate/r4/bar-1-final.jpg
  trajectory: rotate/r4/bar-1-trajectory.csv
  group: r4
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: false
- id: rotate/r4/bar-2
  label: rotate
  initial: rotate/r4/bar-2-initial.jpg
  final: rotate/r4/bar-2-final.jpg
  trajectory: rotate/r4/bar-2-trajectory.csv
  group: r4
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: false
- id: rotate/r4/bar-3
  label: rotate
  initial: rotate/r4/bar-3-initial.jpg
  final: rotate/r4/bar-3-final.jpg
  trajectory: rotate/r4/bar-3-trajectory.csv
  group: r4
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: false
- id: rotate/r4/duck-1
  label: rotate
  initial: rotate/r4/duck-1-initial.jpg
  final: rotate/r4/duck-1-final.jpg
  trajectory: rotate/r4/duck-1-trajectory.csv
  group: r4
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: false
- id: rotate/r4/duck-2
  label: rotate
  initial: rotate/r4/duck-2-initial.jpg
  final: rotate/r4/duck-2-final.jpg
  trajectory: rotate/r4/duck-2-trajectory.csv
  group: r4
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: true
- id: rotate/r4/duck-3
  label: rotate
  initial: rotate/r4/duck-3-initial.jpg
  final: rotate/r4/duck-3-final.jpg
  trajectory: rotate/r4/duck-3-trajectory.csv
  group: r4
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: false
- id: stack/r4/cube-1
  label: stack
  initial: stack/r4/cube-1-initial.jpg
  final: stack/r4/cube-1-final.jpg
  trajectory: stack/r4/cube-1-trajectory.csv
  group: r4
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: false
- id: stack/r4/cube-2
  label: stack
  initial: stack/r4/cube-2-initial.jpg
  final: stack/r4/cube-2-final.jpg
  trajectory: stack/r4/cube-2-trajectory.csv
  group: r4
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: true
- id: stack/r4/cube-3
  label: stack
  initial: stack/r4/cube-3-initial.jpg
  final: stack/r4/cube-3-final.jpg
  trajectory: stack/r4/cube-3-trajectory.csv
  group: r4
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: true
- id: stack/r4/bar-1
  label: stack
  initial: stack/r4/bar-1-initial.jpg
  final: stack/r4/bar-1-final.jpg
  trajectory: stack/r4/bar-1-trajectory.csv
  group: r4
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: false
- id: stack/r4/bar-2
  label: stack
  initial: stack/r4/bar-2-initial.jpg
  final: stack/r4/bar-2-final.jpg
  trajectory: stack/r4/bar-2-trajectory.csv
  group: r4
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: false
- id: stack/r4/bar-3
  label: stack
  initial: stack/r4/bar-3-initial.jpg
  final: stack/r4/bar-3-final.jpg
  trajectory: stack/r4/bar-3-trajectory.csv
  group: r4
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: true
- id: stack/r4/duck-1
  label: stack
  initial: stack/r4/duck-1-initial.jpg
  final: stack/r4/duck-1-final.jpg
  trajectory: stack/r4/duck-1-trajectory.csv
  group: r4
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 1
  complete: false
  arm_initial: false
  arm_final: false
- id: stack/r4/duck-2
  label: stack
  initial: stack/r4/duck-2-initial.jpg
  final: stack/r4/duck-2-final.jpg
  trajectory: stack/r4/duck-2-trajectory.csv
  group: r4
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 2
  complete: false
  arm_initial: false
  arm_final: true
- id: stack/r4/duck-3
  label: stack
  initial: stack/r4/duck-3-initial.jpg
  final: stack/r4/duck-3-final.jpg
  trajectory: stack/r4/duck-3-trajectory.csv
  group: r4
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: false
- id: place-in-tray/r4/cube-1
  label: place-in-tray
  initial: place-in-tray/r4/cube-1-initial.jpg
  final: place-in-tray/r4/cube-1-final.jpg
  trajectory: place-in-tray/r4/cube-1-trajectory.csv
  group: r4
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: false
- id: place-in-tray/r4/cube-2
  label: place-in-tray
  initial: place-in-tray/r4/cube-2-initial.jpg
  final: place-in-tray/r4/cube-2-final.jpg
  trajectory: place-in-tray/r4/cube-2-trajectory.csv
  group: r4
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: false
- id: place-in-tray/r4/cube-3
  label: place-in-tray
  initial: place-in-tray/r4/cube-3-initial.jpg
  final: place-in-tray/r4/cube-3-final.jpg
  trajectory: place-in-tray/r4/cube-3-trajectory.csv
  group: r4
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: false
- id: place-in-tray/r4/bar-1
  label: place-in-tray
  initial: place-in-tray/r4/bar-1-initial.jpg
  final: place-in-tray/r4/bar-1-final.jpg
  trajectory: place-in-tray/r4/bar-1-trajectory.csv
  group: r4
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: false
- id: place-in-tray/r4/bar-2
  label: place-in-tray
  initial: place-in-tray/r4/bar-2-initial.jpg
  final: place-in-tray/r4/bar-2-final.jpg
  trajectory: place-in-tray/r4/bar-2-trajectory.csv
  group: r4
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: true
- id: place-in-tray/r4/bar-3
  label: place-in-tray
  initial: place-in-tray/r4/bar-3-initial.jpg
  final: place-in-tray/r4/bar-3-final.jpg
  trajectory: place-in-tray/r4/bar-3-trajectory.csv
  group: r4
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: false
- id: place-in-tray/r4/duck-1
  label: place-in-tray
  initial: place-in-tray/r4/duck-1-initial.jpg
  final: place-in-tray/r4/duck-1-final.jpg
  trajectory: place-in-tray/r4/duck-1-trajectory.csv
  group: r4
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: true
- id: place-in-tray/r4/duck-2
  label: place-in-tray
  initial: place-in-tray/r4/duck-2-initial.jpg
  final: place-in-tray/r4/duck-2-final.jpg
  trajectory: place-in-tray/r4/duck-2-trajectory.csv
  group: r4
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: false
- id: place-in-tray/r4/duck-3
  label: place-in-tray
  initial: place-in-tray/r4/duck-3-initial.jpg
  final: place-in-tray/r4/duck-3-final.jpg
  trajectory: place-in-tray/r4/duck-3-trajectory.csv
  group: r4
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: false
- id: push/r5/cube-1
  label: push
  initial: push/r5/cube-1-initial.jpg
  final: push/r5/cube-1-final.jpg
  trajectory: push/r5/cube-1-trajectory.csv
  group: r5
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: false
- id: push/r5/cube-2
  label: push
  initial: push/r5/cube-2-initial.jpg
  final: push/r5/cube-2-final.jpg
  trajectory: push/r5/cube-2-trajectory.csv
  group: r5
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: true
- id: push/r5/cube-3
  label: push
  initial: push/r5/cube-3-initial.jpg
  final: push/r5/cube-3-final.jpg
  trajectory: push/r5/cube-3-trajectory.csv
  group: r5
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: true
- id: push/r5/bar-1
  label: push
  initial: push/r5/bar-1-initial.jpg
  final: push/r5/bar-1-final.jpg
  trajectory: push/r5/bar-1-trajectory.csv
  group: r5
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: false
- id: push/r5/bar-2
  label: push
  initial: push/r5/bar-2-initial.jpg
  final: push/r5/bar-2-final.jpg
  trajectory: push/r5/bar-2-trajectory.csv
  group: r5
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: true
- id: push/r5/bar-3
  label: push
  initial: push/r5/bar-3-initial.jpg
  final: push/r5/bar-3-final.jpg
  trajectory: push/r5/bar-3-trajectory.csv
  group: r5
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: true
- id: push/r5/duck-1
  label: push
  initial: push/r5/duck-1-initial.jpg
  final: push/r5/duck-1-final.jpg
  trajectory: push/r5/duck-1-trajectory.csv
  group: r5
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: true
- id: push/r5/duck-2
  label: push
  initial: push/r5/duck-2-initial.jpg
  final: push/r5/duck-2-final.jpg
  trajectory: push/r5/duck-2-trajectory.csv
  group: r5
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: false
- id: push/r5/duck-3
  label: push
  initial: push/r5/duck-3-initial.jpg
  final: push/r5/duck-3-final.jpg
  trajectory: push/r5/duck-3-trajectory.csv
  group: r5
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: false
- id: rotate/r5/cube-1
  label: rotate
  initial: rotate/r5/cube-1-initial.jpg
  final: rotate/r5/cube-1-final.jpg
  trajectory: rotate/r5/cube-1-trajectory.csv
  group: r5
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: false
- id: rotate/r5/cube-2
  label: rotate
  initial: rotate/r5/cube-2-initial.jpg
  final: rotate/r5/cube-2-final.jpg
  trajectory: rotate/r5/cube-2-trajectory.csv
  group: r5
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: false
- id: rotate/r5/cube-3
  label: rotate
  initial: rotate/r5/cube-3-initial.jpg
  final: rotate/r5/cube-3-final.jpg
  trajectory: rotate/r5/cube-3-trajectory.csv
  group: r5
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: false
- id: rotate/r5/bar-1
  label: rotate
  initial: rotate/r5/bar-1-initial.jpg
  final: rotate/r5/bar-1-final.jpg
  trajectory: rotate/r5/bar-1-trajectory.csv
  group: r5
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: false
- id: rotate/r5/bar-2
  label: rotate
  initial: rotate/r5/bar-2-initial.jpg
  final: rotate/r5/bar-2-final.jpg
  trajectory: rotate/r5/bar-2-trajectory.csv
  group: r5
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: false
- id: rotate/r5/bar-3
  label: rotate
  initial: rotate/r5/bar-3-initial.jpg
  final: rotate/r5/bar-3-final.jpg
  trajectory: rotate/r5/bar-3-trajectory.csv
  group: r5
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: false
- id: rotate/r5/duck-1
  label: rotate
  initial: rotate/r5/duck-1-initial.jpg
  final: rotate/r5/duck-1-final.jpg
  trajectory: rotate/r5/duck-1-trajectory.csv
  group: r5
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: false
- id: rotate/r5/duck-2
  label: rotate
  initial: rotate/r5/duck-2-initial.jpg
  final: rotate/r5/duck-2-final.jpg
  trajectory: rotate/r5/duck-2-trajectory.csv
  group: r5
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: false
- id: rotate/r5/duck-3
  label: rotate
  initial: rotate/r5/duck-3-initial.jpg
  final: rotate/r5/duck-3-final.jpg
  trajectory: rotate/r5/duck-3-trajectory.csv
  group: r5
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: false
- id: stack/r5/cube-1
  label: stack
  initial: stack/r5/cube-1-initial.jpg
  final: stack/r5/cube-1-final.jpg
  trajectory: stack/r5/cube-1-trajectory.csv
  group: r5
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: false
- id: stack/r5/cube-2
  label: stack
  initial: stack/r5/cube-2-initial.jpg
  final: stack/r5/cube-2-final.jpg
  trajectory: stack/r5/cube-2-trajectory.csv
  group: r5
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: true
- id: stack/r5/cube-3
  label: stack
  initial: stack/r5/cube-3-initial.jpg
  final: stack/r5/cube-3-final.jpg
  trajectory: stack/r5/cube-3-trajectory.csv
  group: r5
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: false
- id: stack/r5/bar-1
  label: stack
  initial: stack/r5/bar-1-initial.jpg
  final: stack/r5/bar-1-final.jpg
  trajectory: stack/r5/bar-1-trajectory.csv
  group: r5
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: false
- id: stack/r5/bar-2
  label: stack
  initial: stack/r5/bar-2-initial.jpg
  final: stack/r5/bar-2-final.jpg
  trajectory: stack/r5/bar-2-trajectory.csv
  group: r5
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: true
- id: stack/r5/bar-3
  label: stack
  initial: stack/r5/bar-3-initial.jpg
  final: stack/r5/bar-3-final.jpg
  trajectory: stack/r5/bar-3-trajectory.csv
  group: r5
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: false
- id: stack/r5/duck-1
  label: stack
  initial: stack/r5/duck-1-initial.jpg
  final: stack/r5/duck-1-final.jpg
  trajectory: stack/r5/duck-1-trajectory.csv
  group: r5
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 1
  complete: false
  arm_initial: false
  arm_final: false
- id: stack/r5/duck-2
  label: stack
  initial: stack/r5/duck-2-initial.jpg
  final: stack/r5/duck-2-final.jpg
  trajectory: stack/r5/duck-2-trajectory.csv
  group: r5
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 2
  complete: false
  arm_initial: false
  arm_final: false
- id: stack/r5/duck-3
  label: stack
  initial: stack/r5/duck-3-initial.jpg
  final: stack/r5/duck-3-final.jpg
  trajectory: stack/r5/duck-3-trajectory.csv
  group: r5
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 3
  complete: false
  arm_initial: false
  arm_final: false
- id: place-in-tray/r5/cube-1
  label: place-in-tray
  initial: place-in-tray/r5/cube-1-initial.jpg
  final: place-in-tray/r5/cube-1-final.jpg
  trajectory: place-in-tray/r5/cube-1-trajectory.csv
  group: r5
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: true
- id: place-in-tray/r5/cube-2
  label: place-in-tray
  initial: place-in-tray/r5/cube-2-initial.jpg
  final: place-in-tray/r5/cube-2-final.jpg
  trajectory: place-in-tray/r5/cube-2-trajectory.csv
  group: r5
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: false
- id: place-in-tray/r5/cube-3
  label: place-in-tray
  initial: place-in-tray/r5/cube-3-initial.jpg
  final: place-in-tray/r5/cube-3-final.jpg
  trajectory: place-in-tray/r5/cube-3-trajectory.csv
  group: r5
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: false
- id: place-in-tray/r5/bar-1
  label: place-in-tray
  initial: place-in-tray/r5/bar-1-initial.jpg
  final: place-in-tray/r5/bar-1-final.jpg
  trajectory: place-in-tray/r5/bar-1-trajectory.csv
  group: r5
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: false
- id: place-in-tray/r5/bar-2
  label: place-in-tray
  initial: place-in-tray/r5/bar-2-initial.jpg
  final: place-in-tray/r5/bar-2-final.jpg
  trajectory: place-in-tray/r5/bar-2-trajectory.csv
  group: r5
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: true
- id: place-in-tray/r5/bar-3
  label: place-in-tray
  initial: place-in-tray/r5/bar-3-initial.jpg
  final: place-in-tray/r5/bar-3-final.jpg
  trajectory: place-in-tray/r5/bar-3-trajectory.csv
  group: r5
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: false
- id: place-in-tray/r5/duck-1
  label: place-in-tray
  initial: place-in-tray/r5/duck-1-initial.jpg
  final: place-in-tray/r5/duck-1-final.jpg
  trajectory: place-in-tray/r5/duck-1-trajectory.csv
  group: r5
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: true
- id: place-in-tray/r5/duck-2
  label: place-in-tray
  initial: place-in-tray/r5/duck-2-initial.jpg
  final: place-in-tray/r5/duck-2-final.jpg
  trajectory: place-in-tray/r5/duck-2-trajectory.csv
  group: r5
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: false
- id: place-in-tray/r5/duck-3
  label: place-in-tray
  initial: place-in-tray/r5/duck-3-initial.jpg
  final: place-in-tray/r5/duck-3-final.jpg
  trajectory: place-in-tray/r5/duck-3-trajectory.csv
  group: r5
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: false
- id: push/r6/cube-1
  label: push
  initial: push/r6/cube-1-initial.jpg
  final: push/r6/cube-1-final.jpg
  trajectory: push/r6/cube-1-trajectory.csv
  group: r6
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: false
- id: push/r6/cube-2
  label: push
  initial: push/r6/cube-2-initial.jpg
  final: push/r6/cube-2-final.jpg
  trajectory: push/r6/cube-2-trajectory.csv
  group: r6
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: false
- id: push/r6/cube-3
  label: push
  initial: push/r6/cube-3-initial.jpg
  final: push/r6/cube-3-final.jpg
  trajectory: push/r6/cube-3-trajectory.csv
  group: r6
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: false
- id: push/r6/bar-1
  label: push
  initial: push/r6/bar-1-initial.jpg
  final: push/r6/bar-1-final.jpg
  trajectory: push/r6/bar-1-trajectory.csv
  group: r6
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: false
- id: push/r6/bar-2
  label: push
  initial: push/r6/bar-2-initial.jpg
  final: push/r6/bar-2-final.jpg
  trajectory: push/r6/bar-2-trajectory.csv
  group: r6
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: false
- id: push/r6/bar-3
  label: push
  initial: push/r6/bar-3-initial.jpg
  final: push/r6/bar-3-final.jpg
  trajectory: push/r6/bar-3-trajectory.csv
  group: r6
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: true
- id: push/r6/duck-1
  label: push
  initial: push/r6/duck-1-initial.jpg
  final: push/r6/duck-1-final.jpg
  trajectory: push/r6/duck-1-trajectory.csv
  group: r6
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: true
- id: push/r6/duck-2
  label: push
  initial: push/r6/duck-2-initial.jpg
  final: push/r6/duck-2-final.jpg
  trajectory: push/r6/duck-2-trajectory.csv
  group: r6
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: true
- id: push/r6/duck-3
  label: push
  initial: push/r6/duck-3-initial.jpg
  final: push/r6/duck-3-final.jpg
  trajectory: push/r6/duck-3-trajectory.csv
  group: r6
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: false
- id: rotate/r6/cube-1
  label: rotate
  initial: rotate/r6/cube-1-initial.jpg
  final: rotate/r6/cube-1-final.jpg
  trajectory: rotate/r6/cube-1-trajectory.csv
  group: r6
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: false
- id: rotate/r6/cube-2
  label: rotate
  initial: rotate/r6/cube-2-initial.jpg
  final: rotate/r6/cube-2-final.jpg
  trajectory: rotate/r6/cube-2-trajectory.csv
  group: r6
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: false
- id: rotate/r6/cube-3
  label: rotate
  initial: rotate/r6/cube-3-initial.jpg
  final: rotate/r6/cube-3-final.jpg
  trajectory: rotate/r6/cube-3-trajectory.csv
  group: r6
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: false
- id: rotate/r6/bar-1
  label: rotate
  initial: rotate/r6/bar-1-initial.jpg
  final: rotate/r6/bar-1-final.jpg
  trajectory: rotate/r6/bar-1-trajectory.csv
  group: r6
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: true
- id: rotate/r6/bar-2
  label: rotate
  initial: rotate/r6/bar-2-initial.jpg
  final: rotate/r6/bar-2-final.jpg
  trajectory: rotate/r6/bar-2-trajectory.csv
  group: r6
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: false
- id: rotate/r6/bar-3
  label: rotate
  initial: rotate/r6/bar-3-initial.jpg
  final: rotate/r6/bar-3-final.jpg
  trajectory: rotate/r6/bar-3-trajectory.csv
  group: r6
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: true
- id: rotate/r6/duck-1
  label: rotate
  initial: rotate/r6/duck-1-initial.jpg
  final: rotate/r6/duck-1-final.jpg
  trajectory: rotate/r6/duck-1-trajectory.csv
  group: r6
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: true
- id: rotate/r6/duck-2
  label: rotate
  initial: rotate/r6/duck-2-initial.jpg
  final: rotate/r6/duck-2-final.jpg
  trajectory: rotate/r6/duck-2-trajectory.csv
  group: r6
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: false
- id: rotate/r6/duck-3
  label: rotate
  initial: rotate/r6/duck-3-initial.jpg
  final: rotate/r6/duck-3-final.jpg
  trajectory: rotate/r6/duck-3-trajectory.csv
  group: r6
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: false
- id: stack/r6/cube-1
  label: stack
  initial: stack/r6/cube-1-initial.jpg
  final: stack/r6/cube-1-final.jpg
  trajectory: stack/r6/cube-1-trajectory.csv
  group: r6
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: false
- id: stack/r6/cube-2
  label: stack
  initial: stack/r6/cube-2-initial.jpg
  final: stack/r6/cube-2-final.jpg
  trajectory: stack/r6/cube-2-trajectory.csv
  group: r6
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: true
- id: stack/r6/cube-3
  label: stack
  initial: stack/r6/cube-3-initial.jpg
  final: stack/r6/cube-3-final.jpg
  trajectory: stack/r6/cube-3-trajectory.csv
  group: r6
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: false
- id: stack/r6/bar-1
  label: stack
  initial: stack/r6/bar-1-initial.jpg
  final: stack/r6/bar-1-final.jpg
  trajectory: stack/r6/bar-1-trajectory.csv
  group: r6
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: false
- id: stack/r6/bar-2
  label: stack
  initial: stack/r6/bar-2-initial.jpg
  final: stack/r6/bar-2-final.jpg
  trajectory: stack/r6/bar-2-trajectory.csv
  group: r6
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: false
- id: stack/r6/bar-3
  label: stack
  initial: stack/r6/bar-3-initial.jpg
  final: stack/r6/bar-3-final.jpg
  trajectory: stack/r6/bar-3-trajectory.csv
  group: r6
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: true
- id: stack/r6/duck-1
  label: stack
  initial: stack/r6/duck-1-initial.jpg
  final: stack/r6/duck-1-final.jpg
  trajectory: stack/r6/duck-1-trajectory.csv
  group: r6
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 1
  complete: false
  arm_initial: false
  arm_final: false
- id: stack/r6/duck-2
  label: stack
  initial: stack/r6/duck-2-initial.jpg
  final: stack/r6/duck-2-final.jpg
  trajectory: stack/r6/duck-2-trajectory.csv
  group: r6
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 2
  complete: false
  arm_initial: false
  arm_final: true
- id: stack/r6/duck-3
  label: stack
  initial: stack/r6/duck-3-initial.jpg
  final: stack/r6/duck-3-final.jpg
  trajectory: stack/r6/duck-3-trajectory.csv
  group: r6
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 3
  complete: false
  arm_initial: false
  arm_final: false
- id: place-in-tray/r6/cube-1
  label: place-in-tray
  initial: place-in-tray/r6/cube-1-initial.jpg
  final: place-in-tray/r6/cube-1-final.jpg
  trajectory: place-in-tray/r6/cube-1-trajectory.csv
  group: r6
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: false
- id: place-in-tray/r6/cube-2
  label: place-in-tray
  initial: place-in-tray/r6/cube-2-initial.jpg
  final: place-in-tray/r6/cube-2-final.jpg
  trajectory: place-in-tray/r6/cube-2-trajectory.csv
  group: r6
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: false
- id: place-in-tray/r6/cube-3
  label: place-in-tray
  initial: place-in-tray/r6/cube-3-initial.jpg
  final: place-in-tray/r6/cube-3-final.jpg
  trajectory: place-in-tray/r6/cube-3-trajectory.csv
  group: r6
  objects: [cube-a, cube-b, tray]
  object_kind: cube
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: false
- id: place-in-tray/r6/bar-1
  label: place-in-tray
  initial: place-in-tray/r6/bar-1-initial.jpg
  final: place-in-tray/r6/bar-1-final.jpg
  trajectory: place-in-tray/r6/bar-1-trajectory.csv
  group: r6
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: false
- id: place-in-tray/r6/bar-2
  label: place-in-tray
  initial: place-in-tray/r6/bar-2-initial.jpg
  final: place-in-tray/r6/bar-2-final.jpg
  trajectory: place-in-tray/r6/bar-2-trajectory.csv
  group: r6
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: false
- id: place-in-tray/r6/bar-3
  label: place-in-tray
  initial: place-in-tray/r6/bar-3-initial.jpg
  final: place-in-tray/r6/bar-3-final.jpg
  trajectory: place-in-tray/r6/bar-3-trajectory.csv
  group: r6
  objects: [bar-a, bar-b, tray]
  object_kind: bar
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: true
- id: place-in-tray/r6/duck-1
  label: place-in-tray
  initial: place-in-tray/r6/duck-1-initial.jpg
  final: place-in-tray/r6/duck-1-final.jpg
  trajectory: place-in-tray/r6/duck-1-trajectory.csv
  group: r6
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 1
  complete: true
  arm_initial: false
  arm_final: true
- id: place-in-tray/r6/duck-2
  label: place-in-tray
  initial: place-in-tray/r6/duck-2-initial.jpg
  final: place-in-tray/r6/duck-2-final.jpg
  trajectory: place-in-tray/r6/duck-2-trajectory.csv
  group: r6
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 2
  complete: true
  arm_initial: false
  arm_final: false
- id: place-in-tray/r6/duck-3
  label: place-in-tray
  initial: place-in-tray/r6/duck-3-initial.jpg
  final: place-in-tray/r6/duck-3-final.jpg
  trajectory: place-in-tray/r6/duck-3-trajectory.csv
  group: r6
  objects: [duck-a, duck-b, tray]
  object_kind: duck
  repetition: 3
  complete: true
  arm_initial: false
  arm_final: false
