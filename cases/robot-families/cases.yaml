name: robot-families
cases:
- id: open/f1/open-drawer
  label: open
  task: open-drawer
  group: f1
  initial: open/f1/open-drawer-initial.jpg
  final: open/f1/open-drawer-final.jpg
  trajectory: open/f1/open-drawer-trajectory.csv
  objects: [cabinet, drawer, ball, mug]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: dev
- id: open/f1/open-drawer-arm
  label: open
  task: open-drawer
  group: f1
  initial: open/f1/open-drawer-initial.jpg
  final: open/f1/open-drawer-arm-final.jpg
  trajectory: open/f1/open-drawer-arm-trajectory.csv
  objects: [cabinet, drawer, ball, mug]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: dev
- id: open/f1/open-lid
  label: open
  task: open-lid
  group: f1
  initial: open/f1/open-lid-initial.jpg
  final: open/f1/open-lid-final.jpg
  trajectory: open/f1/open-lid-trajectory.csv
  objects: [box, lid, book, bottle]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: dev
- id: open/f1/open-lid-arm
  label: open
  task: open-lid
  group: f1
  initial: open/f1/open-lid-initial.jpg
  final: open/f1/open-lid-arm-final.jpg
  trajectory: open/f1/open-lid-arm-trajectory.csv
  objects: [box, lid, book, bottle]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: dev
- id: open/f1/open-sliding-panel
  label: open
  task: open-sliding-panel
  group: f1
  initial: open/f1/open-sliding-panel-initial.jpg
  final: open/f1/open-sliding-panel-final.jpg
  trajectory: open/f1/open-sliding-panel-trajectory.csv
  objects: [housing, sliding-panel, book, mug]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: open/f1/open-sliding-panel-arm
  label: open
  task: open-sliding-panel
  group: f1
  initial: open/f1/open-sliding-panel-initial.jpg
  final: open/f1/open-sliding-panel-arm-final.jpg
  trajectory: open/f1/open-sliding-panel-arm-trajectory.csv
  objects: [housing, sliding-panel, book, mug]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: open/f1/open-door
  label: open
  task: open-door
  group: f1
  initial: open/f1/open-door-initial.jpg
  final: open/f1/open-door-final.jpg
  trajectory: open/f1/open-door-trajectory.csv
  objects: [cupboard, door, sponge, mug]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: open/f1/open-door-arm
  label: open
  task: open-door
  group: f1
  initial: open/f1/open-door-initial.jpg
  final: open/f1/open-door-arm-final.jpg
  trajectory: open/f1/open-door-arm-trajectory.csv
  objects: [cupboard, door, sponge, mug]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: close/f1/close-drawer
  label: close
  task: close-drawer
  group: f1
  initial: close/f1/close-drawer-initial.jpg
  final: close/f1/close-drawer-final.jpg
  trajectory: close/f1/close-drawer-trajectory.csv
  objects: [cabinet, drawer, bottle, ball]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: dev
- id: close/f1/close-drawer-arm
  label: close
  task: close-drawer
  group: f1
  initial: close/f1/close-drawer-initial.jpg
  final: close/f1/close-drawer-arm-final.jpg
  trajectory: close/f1/close-drawer-arm-trajectory.csv
  objects: [cabinet, drawer, bottle, ball]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: dev
- id: close/f1/close-lid
  label: close
  task: close-lid
  group: f1
  initial: close/f1/close-lid-initial.jpg
  final: close/f1/close-lid-final.jpg
  trajectory: close/f1/close-lid-trajectory.csv
  objects: [box, lid, sponge]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: dev
- id: close/f1/close-lid-arm
  label: close
  task: close-lid
  group: f1
  initial: close/f1/close-lid-initial.jpg
  final: close/f1/close-lid-arm-final.jpg
  trajectory: close/f1/close-lid-arm-trajectory.csv
  objects: [box, lid, sponge]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: dev
- id: close/f1/close-sliding-panel
  label: close
  task: close-sliding-panel
  group: f1
  initial: close/f1/close-sliding-panel-initial.jpg
  final: close/f1/close-sliding-panel-final.jpg
  trajectory: close/f1/close-sliding-panel-trajectory.csv
  objects: [housing, sliding-panel, sponge]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: close/f1/close-sliding-panel-arm
  label: close
  task: close-sliding-panel
  group: f1
  initial: close/f1/close-sliding-panel-initial.jpg
  final: close/f1/close-sliding-panel-arm-final.jpg
  trajectory: close/f1/close-sliding-panel-arm-trajectory.csv
  objects: [housing, sliding-panel, sponge]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: close/f1/close-door
  label: close
  task: close-door
  group: f1
  initial: close/f1/close-door-initial.jpg
  final: close/f1/close-door-final.jpg
  trajectory: close/f1/close-door-trajectory.csv
  objects: [cupboard, door, book, bottle]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: close/f1/close-door-arm
  label: close
  task: close-door
  group: f1
  initial: close/f1/close-door-initial.jpg
  final: close/f1/close-door-arm-final.jpg
  trajectory: close/f1/close-door-arm-trajectory.csv
  objects: [cupboard, door, book, bottle]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: push/f1/push-cube
  label: push
  task: push-cube
  group: f1
  initial: push/f1/push-cube-initial.jpg
  final: push/f1/push-cube-final.jpg
  trajectory: push/f1/push-cube-trajectory.csv
  objects: [cube, ball, bottle]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: dev
- id: push/f1/push-cube-arm
  label: push
  task: push-cube
  group: f1
  initial: push/f1/push-cube-initial.jpg
  final: push/f1/push-cube-arm-final.jpg
  trajectory: push/f1/push-cube-arm-trajectory.csv
  objects: [cube, ball, bottle]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: dev
- id: push/f1/push-puck
  label: push
  task: push-puck
  group: f1
  initial: push/f1/push-puck-initial.jpg
  final: push/f1/push-puck-final.jpg
  trajectory: push/f1/push-puck-trajectory.csv
  objects: [puck, book]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: dev
- id: push/f1/push-puck-arm
  label: push
  task: push-puck
  group: f1
  initial: push/f1/push-puck-initial.jpg
  final: push/f1/push-puck-arm-final.jpg
  trajectory: push/f1/push-puck-arm-trajectory.csv
  objects: [puck, book]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: dev
- id: push/f1/push-bar
  label: push
  task: push-bar
  group: f1
  initial: push/f1/push-bar-initial.jpg
  final: push/f1/push-bar-final.jpg
  trajectory: push/f1/push-bar-trajectory.csv
  objects: [bar, ball]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: push/f1/push-bar-arm
  label: push
  task: push-bar
  group: f1
  initial: push/f1/push-bar-initial.jpg
  final: push/f1/push-bar-arm-final.jpg
  trajectory: push/f1/push-bar-arm-trajectory.csv
  objects: [bar, ball]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: push/f1/push-box-to-corner
  label: push
  task: push-box-to-corner
  group: f1
  initial: push/f1/push-box-to-corner-initial.jpg
  final: push/f1/push-box-to-corner-final.jpg
  trajectory: push/f1/push-box-to-corner-trajectory.csv
  objects: [box, corner-walls, ball, mug]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: push/f1/push-box-to-corner-arm
  label: push
  task: push-box-to-corner
  group: f1
  initial: push/f1/push-box-to-corner-initial.jpg
  final: push/f1/push-box-to-corner-arm-final.jpg
  trajectory: push/f1/push-box-to-corner-arm-trajectory.csv
  objects: [box, corner-walls, ball, mug]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: press/f1/press-side-button
  label: press
  task: press-side-button
  group: f1
  initial: press/f1/press-side-button-initial.jpg
  final: press/f1/press-side-button-final.jpg
  trajectory: press/f1/press-side-button-trajectory.csv
  objects: [button-box, button, ball]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: dev
- id: press/f1/press-side-button-arm
  label: press
  task: press-side-button
  group: f1
  initial: press/f1/press-side-button-initial.jpg
  final: press/f1/press-side-button-arm-final.jpg
  trajectory: press/f1/press-side-button-arm-trajectory.csv
  objects: [button-box, button, ball]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: dev
- id: press/f1/press-console-button
  label: press
  task: press-console-button
  group: f1
  initial: press/f1/press-console-button-initial.jpg
  final: press/f1/press-console-button-final.jpg
  trajectory: press/f1/press-console-button-trajectory.csv
  objects: [console, button, bottle, sponge]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: dev
- id: press/f1/press-console-button-arm
  label: press
  task: press-console-button
  group: f1
  initial: press/f1/press-console-button-initial.jpg
  final: press/f1/press-console-button-arm-final.jpg
  trajectory: press/f1/press-console-button-arm-trajectory.csv
  objects: [console, button, bottle, sponge]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: dev
- id: press/f1/press-rocker
  label: press
  task: press-rocker
  group: f1
  initial: press/f1/press-rocker-initial.jpg
  final: press/f1/press-rocker-final.jpg
  trajectory: press/f1/press-rocker-trajectory.csv
  objects: [switch-box, rocker, bottle]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: press/f1/press-rocker-arm
  label: press
  task: press-rocker
  group: f1
  initial: press/f1/press-rocker-initial.jpg
  final: press/f1/press-rocker-arm-final.jpg
  trajectory: press/f1/press-rocker-arm-trajectory.csv
  objects: [switch-box, rocker, bottle]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: press/f1/press-lever
  label: press
  task: press-lever
  group: f1
  initial: press/f1/press-lever-initial.jpg
  final: press/f1/press-lever-final.jpg
  trajectory: press/f1/press-lever-trajectory.csv
  objects: [lever-base, lever, sponge, ball]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: press/f1/press-lever-arm
  label: press
  task: press-lever
  group: f1
  initial: press/f1/press-lever-initial.jpg
  final: press/f1/press-lever-arm-final.jpg
  trajectory: press/f1/press-lever-arm-trajectory.csv
  objects: [lever-base, lever, sponge, ball]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: pick-place/f1/place-on-plate
  label: pick-place
  task: place-on-plate
  group: f1
  initial: pick-place/f1/place-on-plate-initial.jpg
  final: pick-place/f1/place-on-plate-final.jpg
  trajectory: pick-place/f1/place-on-plate-trajectory.csv
  objects: [cube, plate, bottle, ball]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: dev
- id: pick-place/f1/place-on-plate-arm
  label: pick-place
  task: place-on-plate
  group: f1
  initial: pick-place/f1/place-on-plate-initial.jpg
  final: pick-place/f1/place-on-plate-arm-final.jpg
  trajectory: pick-place/f1/place-on-plate-arm-trajectory.csv
  objects: [cube, plate, bottle, ball]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: dev
- id: pick-place/f1/place-in-bin
  label: pick-place
  task: place-in-bin
  group: f1
  initial: pick-place/f1/place-in-bin-initial.jpg
  final: pick-place/f1/place-in-bin-final.jpg
  trajectory: pick-place/f1/place-in-bin-trajectory.csv
  objects: [can, bin, book]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: dev
- id: pick-place/f1/place-in-bin-arm
  label: pick-place
  task: place-in-bin
  group: f1
  initial: pick-place/f1/place-in-bin-initial.jpg
  final: pick-place/f1/place-in-bin-arm-final.jpg
  trajectory: pick-place/f1/place-in-bin-arm-trajectory.csv
  objects: [can, bin, book]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: dev
- id: pick-place/f1/place-on-shelf
  label: pick-place
  task: place-on-shelf
  group: f1
  initial: pick-place/f1/place-on-shelf-initial.jpg
  final: pick-place/f1/place-on-shelf-final.jpg
  trajectory: pick-place/f1/place-on-shelf-trajectory.csv
  objects: [block, shelf, mug]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: pick-place/f1/place-on-shelf-arm
  label: pick-place
  task: place-on-shelf
  group: f1
  initial: pick-place/f1/place-on-shelf-initial.jpg
  final: pick-place/f1/place-on-shelf-arm-final.jpg
  trajectory: pick-place/f1/place-on-shelf-arm-trajectory.csv
  objects: [block, shelf, mug]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: pick-place/f1/place-on-pad
  label: pick-place
  task: place-on-pad
  group: f1
  initial: pick-place/f1/place-on-pad-initial.jpg
  final: pick-place/f1/place-on-pad-final.jpg
  trajectory: pick-place/f1/place-on-pad-trajectory.csv
  objects: [disc, target-pad, mug]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: pick-place/f1/place-on-pad-arm
  label: pick-place
  task: place-on-pad
  group: f1
  initial: pick-place/f1/place-on-pad-initial.jpg
  final: pick-place/f1/place-on-pad-arm-final.jpg
  trajectory: pick-place/f1/place-on-pad-arm-trajectory.csv
  objects: [disc, target-pad, mug]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: turn/f1/turn-knob
  label: turn
  task: turn-knob
  group: f1
  initial: turn/f1/turn-knob-initial.jpg
  final: turn/f1/turn-knob-final.jpg
  trajectory: turn/f1/turn-knob-trajectory.csv
  objects: [dial-plate, knob, ball, book]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: dev
- id: turn/f1/turn-knob-arm
  label: turn
  task: turn-knob
  group: f1
  initial: turn/f1/turn-knob-initial.jpg
  final: turn/f1/turn-knob-arm-final.jpg
  trajectory: turn/f1/turn-knob-arm-trajectory.csv
  objects: [dial-plate, knob, ball, book]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: dev
- id: turn/f1/turn-faucet
  label: turn
  task: turn-faucet
  group: f1
  initial: turn/f1/turn-faucet-initial.jpg
  final: turn/f1/turn-faucet-final.jpg
  trajectory: turn/f1/turn-faucet-trajectory.csv
  objects: [faucet, faucet-handle, mug]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: dev
- id: turn/f1/turn-faucet-arm
  label: turn
  task: turn-faucet
  group: f1
  initial: turn/f1/turn-faucet-initial.jpg
  final: turn/f1/turn-faucet-arm-final.jpg
  trajectory: turn/f1/turn-faucet-arm-trajectory.csv
  objects: [faucet, faucet-handle, mug]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: dev
- id: turn/f1/turn-valve
  label: turn
  task: turn-valve
  group: f1
  initial: turn/f1/turn-valve-initial.jpg
  final: turn/f1/turn-valve-final.jpg
  trajectory: turn/f1/turn-valve-trajectory.csv
  objects: [valve, valve-wheel, book, sponge]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: turn/f1/turn-valve-arm
  label: turn
  task: turn-valve
  group: f1
  initial: turn/f1/turn-valve-initial.jpg
  final: turn/f1/turn-valve-arm-final.jpg
  trajectory: turn/f1/turn-valve-arm-trajectory.csv
  objects: [valve, valve-wheel, book, sponge]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: turn/f1/turn-crank
  label: turn
  task: turn-crank
  group: f1
  initial: turn/f1/turn-crank-initial.jpg
  final: turn/f1/turn-crank-final.jpg
  trajectory: turn/f1/turn-crank-trajectory.csv
  objects: [crank-box, crank, mug]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: turn/f1/turn-crank-arm
  label: turn
  task: turn-crank
  group: f1
  initial: turn/f1/turn-crank-initial.jpg
  final: turn/f1/turn-crank-arm-final.jpg
  trajectory: turn/f1/turn-crank-arm-trajectory.csv
  objects: [crank-box, crank, mug]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: open/f2/open-drawer
  label: open
  task: open-drawer
  group: f2
  initial: open/f2/open-drawer-initial.jpg
  final: open/f2/open-drawer-final.jpg
  trajectory: open/f2/open-drawer-trajectory.csv
  objects: [cabinet, drawer, sponge]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: dev
- id: open/f2/open-drawer-arm
  label: open
  task: open-drawer
  group: f2
  initial: open/f2/open-drawer-initial.jpg
  final: open/f2/open-drawer-arm-final.jpg
  trajectory: open/f2/open-drawer-arm-trajectory.csv
  objects: [cabinet, drawer, sponge]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: dev
- id: open/f2/open-lid
  label: open
  task: open-lid
  group: f2
  initial: open/f2/open-lid-initial.jpg
  final: open/f2/open-lid-final.jpg
  trajectory: open/f2/open-lid-trajectory.csv
  objects: [box, lid, bottle]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: dev
- id: open/f2/open-lid-arm
  label: open
  task: open-lid
  group: f2
  initial: open/f2/open-lid-initial.jpg
  final: open/f2/open-lid-arm-final.jpg
  trajectory: open/f2/open-lid-arm-trajectory.csv
  objects: [box, lid, bottle]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: dev
- id: open/f2/open-sliding-panel
  label: open
  task: open-sliding-panel
  group: f2
  initial: open/f2/open-sliding-panel-initial.jpg
  final: open/f2/open-sliding-panel-final.jpg
  trajectory: open/f2/open-sliding-panel-trajectory.csv
  objects: [housing, sliding-panel, ball]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: open/f2/open-sliding-panel-arm
  label: open
  task: open-sliding-panel
  group: f2
  initial: open/f2/open-sliding-panel-initial.jpg
  final: open/f2/open-sliding-panel-arm-final.jpg
  trajectory: open/f2/open-sliding-panel-arm-trajectory.csv
  objects: [housing, sliding-panel, ball]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: open/f2/open-door
  label: open
  task: open-door
  group: f2
  initial: open/f2/open-door-initial.jpg
  final: open/f2/open-door-final.jpg
  trajectory: open/f2/open-door-trajectory.csv
  objects: [cupboard, door, mug]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: open/f2/open-door-arm
  label: open
  task: open-door
  group: f2
  initial: open/f2/open-door-initial.jpg
  final: open/f2/open-door-arm-final.jpg
  trajectory: open/f2/open-door-arm-trajectory.csv
  objects: [cupboard, door, mug]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: close/f2/close-drawer
  label: close
  task: close-drawer
  group: f2
  initial: close/f2/close-drawer-initial.jpg
  final: close/f2/close-drawer-final.jpg
  trajectory: close/f2/close-drawer-trajectory.csv
  objects: [cabinet, drawer, mug, sponge]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: dev
- id: close/f2/close-drawer-arm
  label: close
  task: close-drawer
  group: f2
  initial: close/f2/close-drawer-initial.jpg
  final: close/f2/close-drawer-arm-final.jpg
  trajectory: close/f2/close-drawer-arm-trajectory.csv
  objects: [cabinet, drawer, mug, sponge]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: dev
- id: close/f2/close-lid
  label: close
  task: close-lid
  group: f2
  initial: close/f2/close-lid-initial.jpg
  final: close/f2/close-lid-final.jpg
  trajectory: close/f2/close-lid-trajectory.csv
  objects: [box, lid, bottle]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: dev
- id: close/f2/close-lid-arm
  label: close
  task: close-lid
  group: f2
  initial: close/f2/close-lid-initial.jpg
  final: close/f2/close-lid-arm-final.jpg
  trajectory: close/f2/close-lid-arm-trajectory.csv
  objects: [box, lid, bottle]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: dev
- id: close/f2/close-sliding-panel
  label: close
  task: close-sliding-panel
  group: f2
  initial: close/f2/close-sliding-panel-initial.jpg
  final: close/f2/close-sliding-panel-final.jpg
  trajectory: close/f2/close-sliding-panel-trajectory.csv
  objects: [housing, sliding-panel, sponge, mug]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: close/f2/close-sliding-panel-arm
  label: close
  task: close-sliding-panel
  group: f2
  initial: close/f2/close-sliding-panel-initial.jpg
  final: close/f2/close-sliding-panel-arm-final.jpg
  trajectory: close/f2/close-sliding-panel-arm-trajectory.csv
  objects: [housing, sliding-panel, sponge, mug]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: close/f2/close-door
  label: close
  task: close-door
  group: f2
  initial: close/f2/close-door-initial.jpg
  final: close/f2/close-door-final.jpg
  trajectory: close/f2/close-door-trajectory.csv
  objects: [cupboard, door, ball]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: close/f2/close-door-arm
  label: close
  task: close-door
  group: f2
  initial: close/f2/close-door-initial.jpg
  final: close/f2/close-door-arm-final.jpg
  trajectory: close/f2/close-door-arm-trajectory.csv
  objects: [cupboard, door, ball]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: push/f2/push-cube
  label: push
  task: push-cube
  group: f2
  initial: push/f2/push-cube-initial.jpg
  final: push/f2/push-cube-final.jpg
  trajectory: push/f2/push-cube-trajectory.csv
  objects: [cube, bottle]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: dev
- id: push/f2/push-cube-arm
  label: push
  task: push-cube
  group: f2
  initial: push/f2/push-cube-initial.jpg
  final: push/f2/push-cube-arm-final.jpg
  trajectory: push/f2/push-cube-arm-trajectory.csv
  objects: [cube, bottle]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: dev
- id: push/f2/push-puck
  label: push
  task: push-puck
  group: f2
  initial: push/f2/push-puck-initial.jpg
  final: push/f2/push-puck-final.jpg
  trajectory: push/f2/push-puck-trajectory.csv
  objects: [puck, sponge, bottle]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: dev
- id: push/f2/push-puck-arm
  label: push
  task: push-puck
  group: f2
  initial: push/f2/push-puck-initial.jpg
  final: push/f2/push-puck-arm-final.jpg
  trajectory: push/f2/push-puck-arm-trajectory.csv
  objects: [puck, sponge, bottle]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: dev
- id: push/f2/push-bar
  label: push
  task: push-bar
  group: f2
  initial: push/f2/push-bar-initial.jpg
  final: push/f2/push-bar-final.jpg
  trajectory: push/f2/push-bar-trajectory.csv
  objects: [bar, mug]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: push/f2/push-bar-arm
  label: push
  task: push-bar
  group: f2
  initial: push/f2/push-bar-initial.jpg
  final: push/f2/push-bar-arm-final.jpg
  trajectory: push/f2/push-bar-arm-trajectory.csv
  objects: [bar, mug]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: push/f2/push-box-to-corner
  label: push
  task: push-box-to-corner
  group: f2
  initial: push/f2/push-box-to-corner-initial.jpg
  final: push/f2/push-box-to-corner-final.jpg
  trajectory: push/f2/push-box-to-corner-trajectory.csv
  objects: [box, corner-walls, book, mug]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: push/f2/push-box-to-corner-arm
  label: push
  task: push-box-to-corner
  group: f2
  initial: push/f2/push-box-to-corner-initial.jpg
  final: push/f2/push-box-to-corner-arm-final.jpg
  trajectory: push/f2/push-box-to-corner-arm-trajectory.csv
  objects: [box, corner-walls, book, mug]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: press/f2/press-side-button
  label: press
  task: press-side-button
  group: f2
  initial: press/f2/press-side-button-initial.jpg
  final: press/f2/press-side-button-final.jpg
  trajectory: press/f2/press-side-button-trajectory.csv
  objects: [button-box, button, book, sponge]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: dev
- id: press/f2/press-side-button-arm
  label: press
  task: press-side-button
  group: f2
  initial: press/f2/press-side-button-initial.jpg
  final: press/f2/press-side-button-arm-final.jpg
  trajectory: press/f2/press-side-button-arm-trajectory.csv
  objects: [button-box, button, book, sponge]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: dev
- id: press/f2/press-console-button
  label: press
  task: press-console-button
  group: f2
  initial: press/f2/press-console-button-initial.jpg
  final: press/f2/press-console-button-final.jpg
  trajectory: press/f2/press-console-button-trajectory.csv
  objects: [console, button, mug, bottle]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: dev
- id: press/f2/press-console-button-arm
  label: press
  task: press-console-button
  group: f2
  initial: press/f2/press-console-button-initial.jpg
  final: press/f2/press-console-button-arm-final.jpg
  trajectory: press/f2/press-console-button-arm-trajectory.csv
  objects: [console, button, mug, bottle]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: dev
- id: press/f2/press-rocker
  label: press
  task: press-rocker
  group: f2
  initial: press/f2/press-rocker-initial.jpg
  final: press/f2/press-rocker-final.jpg
  trajectory: press/f2/press-rocker-trajectory.csv
  objects: [switch-box, rocker, ball]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: press/f2/press-rocker-arm
  label: press
  task: press-rocker
  group: f2
  initial: press/f2/press-rocker-initial.jpg
  final: press/f2/press-rocker-arm-final.jpg
  trajectory: press/f2/press-rocker-arm-trajectory.csv
  objects: [switch-box, rocker, ball]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: press/f2/press-lever
  label: press
  task: press-lever
  group: f2
  initial: press/f2/press-lever-initial.jpg
  final: press/f2/press-lever-final.jpg
  trajectory: press/f2/press-lever-trajectory.csv
  objects: [lever-base, lever, ball, book]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: press/f2/press-lever-arm
  label: press
  task: press-lever
  group: f2
  initial: press/f2/press-lever-initial.jpg
  final: press/f2/press-lever-arm-final.jpg
  trajectory: press/f2/press-lever-arm-trajectory.csv
  objects: [lever-base, lever, ball, book]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: pick-place/f2/place-on-plate
  label: pick-place
  task: place-on-plate
  group: f2
  initial: pick-place/f2/place-on-plate-initial.jpg
  final: pick-place/f2/place-on-plate-final.jpg
  trajectory: pick-place/f2/place-on-plate-trajectory.csv
  objects: [cube, plate, sponge, mug]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: dev
- id: pick-place/f2/place-on-plate-arm
  label: pick-place
  task: place-on-plate
  group: f2
  initial: pick-place/f2/place-on-plate-initial.jpg
  final: pick-place/f2/place-on-plate-arm-final.jpg
  trajectory: pick-place/f2/place-on-plate-arm-trajectory.csv
  objects: [cube, plate, sponge, mug]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: dev
- id: pick-place/f2/place-in-bin
  label: pick-place
  task: place-in-bin
  group: f2
  initial: pick-place/f2/place-in-bin-initial.jpg
  final: pick-place/f2/place-in-bin-final.jpg
  trajectory: pick-place/f2/place-in-bin-trajectory.csv
  objects: [can, bin, ball, book]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: dev
- id: pick-place/f2/place-in-bin-arm
  label: pick-place
  task: place-in-bin
  group: f2
  initial: pick-place/f2/place-in-bin-initial.jpg
  final: pick-place/f2/place-in-bin-arm-final.jpg
  trajectory: pick-place/f2/place-in-bin-arm-trajectory.csv
  objects: [can, bin, ball, book]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: dev
- id: pick-place/f2/place-on-shelf
  label: pick-place
  task: place-on-shelf
  group: f2
  initial: pick-place/f2/place-on-shelf-initial.jpg
  final: pick-place/f2/place-on-shelf-final.jpg
  trajectory: pick-place/f2/place-on-shelf-trajectory.csv
  objects: [block, shelf, sponge]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: pick-place/f2/place-on-shelf-arm
  label: pick-place
  task: place-on-shelf
  group: f2
  initial: pick-place/f2/place-on-shelf-initial.jpg
  final: pick-place/f2/place-on-shelf-arm-final.jpg
  trajectory: pick-place/f2/place-on-shelf-arm-trajectory.csv
  objects: [block, shelf, sponge]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: pick-place/f2/place-on-pad
  label: pick-place
  task: place-on-pad
  group: f2
  initial: pick-place/f2/place-on-pad-initial.jpg
  final: pick-place/f2/place-on-pad-final.jpg
  trajectory: pick-place/f2/place-on-pad-trajectory.csv
  objects: [disc, target-pad, ball, sponge]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: pick-place/f2/place-on-pad-arm
  label: pick-place
  task: place-on-pad
  group: f2
  initial: pick-place/f2/place-on-pad-initial.jpg
  final: pick-place/f2/place-on-pad-arm-final.jpg
  trajectory: pick-place/f2/place-on-pad-arm-trajectory.csv
  objects: [disc, target-pad, ball, sponge]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: turn/f2/turn-knob
  label: turn
  task: turn-knob
  group: f2
  initial: turn/f2/turn-knob-initial.jpg
  final: turn/f2/turn-knob-final.jpg
  trajectory: turn/f2/turn-knob-trajectory.csv
  objects: [dial-plate, knob, bottle, mug]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: dev
- id: turn/f2/turn-knob-arm
  label: turn
  task: turn-knob
  group: f2
  initial: turn/f2/turn-knob-initial.jpg
  final: turn/f2/turn-knob-arm-final.jpg
  trajectory: turn/f2/turn-knob-arm-trajectory.csv
  objects: [dial-plate, knob, bottle, mug]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: dev
- id: turn/f2/turn-faucet
  label: turn
  task: turn-faucet
  group: f2
  initial: turn/f2/turn-faucet-initial.jpg
  final: turn/f2/turn-faucet-final.jpg
  trajectory: turn/f2/turn-faucet-trajectory.csv
  objects: [faucet, faucet-handle, book, mug]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: dev
- id: turn/f2/turn-faucet-arm
  label: turn
  task: turn-faucet
  group: f2
  initial: turn/f2/turn-faucet-initial.jpg
  final: turn/f2/turn-faucet-arm-final.jpg
  trajectory: turn/f2/turn-faucet-arm-trajectory.csv
  objects: [faucet, faucet-handle, book, mug]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: dev
- id: turn/f2/turn-valve
  label: turn
  task: turn-valve
  group: f2
  initial: turn/f2/turn-valve-initial.jpg
  final: turn/f2/turn-valve-final.jpg
  trajectory: turn/f2/turn-valve-trajectory.csv
  objects: [valve, valve-wheel, ball, sponge]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: turn/f2/turn-valve-arm
  label: turn
  task: turn-valve
  group: f2
  initial: turn/f2/turn-valve-initial.jpg
  final: turn/f2/turn-valve-arm-final.jpg
  trajectory: turn/f2/turn-valve-arm-trajectory.csv
  objects: [valve, valve-wheel, ball, sponge]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: turn/f2/turn-crank
  label: turn
  task: turn-crank
  group: f2
  initial: turn/f2/turn-crank-initial.jpg
  final: turn/f2/turn-crank-final.jpg
  trajectory: turn/f2/turn-crank-trajectory.csv
  objects: [crank-box, crank, bottle, sponge]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: turn/f2/turn-crank-arm
  label: turn
  task: turn-crank
  group: f2
  initial: turn/f2/turn-crank-initial.jpg
  final: turn/f2/turn-crank-arm-final.jpg
  trajectory: turn/f2/turn-crank-arm-trajectory.csv
  objects: [crank-box, crank, bottle, sponge]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: open/f3/open-drawer
  label: open
  task: open-drawer
  group: f3
  initial: open/f3/open-drawer-initial.jpg
  final: open/f3/open-drawer-final.jpg
  trajectory: open/f3/open-drawer-trajectory.csv
  objects: [cabinet, drawer, book, sponge]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: dev
- id: open/f3/open-drawer-arm
  label: open
  task: open-drawer
  group: f3
  initial: open/f3/open-drawer-initial.jpg
  final: open/f3/open-drawer-arm-final.jpg
  trajectory: open/f3/open-drawer-arm-trajectory.csv
  objects: [cabinet, drawer, book, sponge]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: dev
- id: open/f3/open-lid
  label: open
  task: open-lid
  group: f3
  initial: open/f3/open-lid-initial.jpg
  final: open/f3/open-lid-final.jpg
  trajectory: open/f3/open-lid-trajectory.csv
  objects: [box, lid, mug, bottle]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: dev
- id: open/f3/open-lid-arm
  label: open
  task: open-lid
  group: f3
  initial: open/f3/open-lid-initial.jpg
  final: open/f3/open-lid-arm-final.jpg
  trajectory: open/f3/open-lid-arm-trajectory.csv
  objects: [box, lid, mug, bottle]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: dev
- id: open/f3/open-sliding-panel
  label: open
  task: open-sliding-panel
  group: f3
  initial: open/f3/open-sliding-panel-initial.jpg
  final: open/f3/open-sliding-panel-final.jpg
  trajectory: open/f3/open-sliding-panel-trajectory.csv
  objects: [housing, sliding-panel, mug, sponge]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: open/f3/open-sliding-panel-arm
  label: open
  task: open-sliding-panel
  group: f3
  initial: open/f3/open-sliding-panel-initial.jpg
  final: open/f3/open-sliding-panel-arm-final.jpg
  trajectory: open/f3/open-sliding-panel-arm-trajectory.csv
  objects: [housing, sliding-panel, mug, sponge]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: open/f3/open-door
  label: open
  task: open-door
  group: f3
  initial: open/f3/open-door-initial.jpg
  final: open/f3/open-door-final.jpg
  trajectory: open/f3/open-door-trajectory.csv
  objects: [cupboard, door, bottle]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: open/f3/open-door-arm
  label: open
  task: open-door
  group: f3
  initial: open/f3/open-door-initial.jpg
  final: open/f3/open-door-arm-final.jpg
  trajectory: open/f3/open-door-arm-trajectory.csv
  objects: [cupboard, door, bottle]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: close/f3/close-drawer
  label: close
  task: close-drawer
  group: f3
  initial: close/f3/close-drawer-initial.jpg
  final: close/f3/close-drawer-final.jpg
  trajectory: close/f3/close-drawer-trajectory.csv
  objects: [cabinet, drawer, ball, book]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: dev
- id: close/f3/close-drawer-arm
  label: close
  task: close-drawer
  group: f3
  initial: close/f3/close-drawer-initial.jpg
  final: close/f3/close-drawer-arm-final.jpg
  trajectory: close/f3/close-drawer-arm-trajectory.csv
  objects: [cabinet, drawer, ball, book]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: dev
- id: close/f3/close-lid
  label: close
  task: close-lid
  group: f3
  initial: close/f3/close-lid-initial.jpg
  final: close/f3/close-lid-final.jpg
  trajectory: close/f3/close-lid-trajectory.csv
  objects: [box, lid, bottle, sponge]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: dev
- id: close/f3/close-lid-arm
  label: close
  task: close-lid
  group: f3
  initial: close/f3/close-lid-initial.jpg
  final: close/f3/close-lid-arm-final.jpg
  trajectory: close/f3/close-lid-arm-trajectory.csv
  objects: [box, lid, bottle, sponge]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: dev
- id: close/f3/close-sliding-panel
  label: close
  task: close-sliding-panel
  group: f3
  initial: close/f3/close-sliding-panel-initial.jpg
  final: close/f3/close-sliding-panel-final.jpg
  trajectory: close/f3/close-sliding-panel-trajectory.csv
  objects: [housing, sliding-panel, bottle, book]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: close/f3/close-sliding-panel-arm
  label: close
  task: close-sliding-panel
  group: f3
  initial: close/f3/close-sliding-panel-initial.jpg
  final: close/f3/close-sliding-panel-arm-final.jpg
  trajectory: close/f3/close-sliding-panel-arm-trajectory.csv
  objects: [housing, sliding-panel, bottle, book]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: close/f3/close-door
  label: close
  task: close-door
  group: f3
  initial: close/f3/close-door-initial.jpg
  final: close/f3/close-door-final.jpg
  trajectory: close/f3/close-door-trajectory.csv
  objects: [cupboard, door, mug, sponge]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: close/f3/close-door-arm
  label: close
  task: close-door
  group: f3
  initial: close/f3/close-door-initial.jpg
  final: close/f3/close-door-arm-final.jpg
  trajectory: close/f3/close-door-arm-trajectory.csv
  objects: [cupboard, door, mug, sponge]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: push/f3/push-cube
  label: push
  task: push-cube
  group: f3
  initial: push/f3/push-cube-initial.jpg
  final: push/f3/push-cube-final.jpg
  trajectory: push/f3/push-cube-trajectory.csv
  objects: [cube, bottle]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: dev
- id: push/f3/push-cube-arm
  label: push
  task: push-cube
  group: f3
  initial: push/f3/push-cube-initial.jpg
  final: push/f3/push-cube-arm-final.jpg
  trajectory: push/f3/push-cube-arm-trajectory.csv
  objects: [cube, bottle]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: dev
- id: push/f3/push-puck
  label: push
  task: push-puck
  group: f3
  initial: push/f3/push-puck-initial.jpg
  final: push/f3/push-puck-final.jpg
  trajectory: push/f3/push-puck-trajectory.csv
  objects: [puck, bottle, mug]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: dev
- id: push/f3/push-puck-arm
  label: push
  task: push-puck
  group: f3
  initial: push/f3/push-puck-initial.jpg
  final: push/f3/push-puck-arm-final.jpg
  trajectory: push/f3/push-puck-arm-trajectory.csv
  objects: [puck, bottle, mug]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: dev
- id: push/f3/push-bar
  label: push
  task: push-bar
  group: f3
  initial: push/f3/push-bar-initial.jpg
  final: push/f3/push-bar-final.jpg
  trajectory: push/f3/push-bar-trajectory.csv
  objects: [bar, mug, bottle]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: push/f3/push-bar-arm
  label: push
  task: push-bar
  group: f3
  initial: push/f3/push-bar-initial.jpg
  final: push/f3/push-bar-arm-final.jpg
  trajectory: push/f3/push-bar-arm-trajectory.csv
  objects: [bar, mug, bottle]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: push/f3/push-box-to-corner
  label: push
  task: push-box-to-corner
  group: f3
  initial: push/f3/push-box-to-corner-initial.jpg
  final: push/f3/push-box-to-corner-final.jpg
  trajectory: push/f3/push-box-to-corner-trajectory.csv
  objects: [box, corner-walls, mug, bottle]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: push/f3/push-box-to-corner-arm
  label: push
  task: push-box-to-corner
  group: f3
  initial: push/f3/push-box-to-corner-initial.jpg
  final: push/f3/push-box-to-corner-arm-final.jpg
  trajectory: push/f3/push-box-to-corner-arm-trajectory.csv
  objects: [box, corner-walls, mug, bottle]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: press/f3/press-side-button
  label: press
  task: press-side-button
  group: f3
  initial: press/f3/press-side-button-initial.jpg
  final: press/f3/press-side-button-final.jpg
  trajectory: press/f3/press-side-button-trajectory.csv
  objects: [button-box, button, sponge]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: dev
- id: press/f3/press-side-button-arm
  label: press
  task: press-side-button
  group: f3
  initial: press/f3/press-side-button-initial.jpg
  final: press/f3/press-side-button-arm-final.jpg
  trajectory: press/f3/press-side-button-arm-trajectory.csv
  objects: [button-box, button, sponge]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: dev
- id: press/f3/press-console-button
  label: press
  task: press-console-button
  group: f3
  initial: press/f3/press-console-button-initial.jpg
  final: press/f3/press-console-button-final.jpg
  trajectory: press/f3/press-console-button-trajectory.csv
  objects: [console, button, book]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: dev
- id: press/f3/press-console-button-arm
  label: press
  task: press-console-button
  group: f3
  initial: press/f3/press-console-button-initial.jpg
  final: press/f3/press-console-button-arm-final.jpg
  trajectory: press/f3/press-console-button-arm-trajectory.csv
  objects: [console, button, book]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: dev
- id: press/f3/press-rocker
  label: press
  task: press-rocker
  group: f3
  initial: press/f3/press-rocker-initial.jpg
  final: press/f3/press-rocker-final.jpg
  trajectory: press/f3/press-rocker-trajectory.csv
  objects: [switch-box, rocker, sponge, book]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: press/f3/press-rocker-arm
  label: press
  task: press-rocker
  group: f3
  initial: press/f3/press-rocker-initial.jpg
  final: press/f3/press-rocker-arm-final.jpg
  trajectory: press/f3/press-rocker-arm-trajectory.csv
  objects: [switch-box, rocker, sponge, book]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: press/f3/press-lever
  label: press
  task: press-lever
  group: f3
  initial: press/f3/press-lever-initial.jpg
  final: press/f3/press-lever-final.jpg
  trajectory: press/f3/press-lever-trajectory.csv
  objects: [lever-base, lever, bottle]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: press/f3/press-lever-arm
  label: press
  task: press-lever
  group: f3
  initial: press/f3/press-lever-initial.jpg
  final: press/f3/press-lever-arm-final.jpg
  trajectory: press/f3/press-lever-arm-trajectory.csv
  objects: [lever-base, lever, bottle]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: pick-place/f3/place-on-plate
  label: pick-place
  task: place-on-plate
  group: f3
  initial: pick-place/f3/place-on-plate-initial.jpg
  final: pick-place/f3/place-on-plate-final.jpg
  trajectory: pick-place/f3/place-on-plate-trajectory.csv
  objects: [cube, plate, mug, sponge]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: dev
- id: pick-place/f3/place-on-plate-arm
  label: pick-place
  task: place-on-plate
  group: f3
  initial: pick-place/f3/place-on-plate-initial.jpg
  final: pick-place/f3/place-on-plate-arm-final.jpg
  trajectory: pick-place/f3/place-on-plate-arm-trajectory.csv
  objects: [cube, plate, mug, sponge]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: dev
- id: pick-place/f3/place-in-bin
  label: pick-place
  task: place-in-bin
  group: f3
  initial: pick-place/f3/place-in-bin-initial.jpg
  final: pick-place/f3/place-in-bin-final.jpg
  trajectory: pick-place/f3/place-in-bin-trajectory.csv
  objects: [can, bin, mug, sponge]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: dev
- id: pick-place/f3/place-in-bin-arm
  label: pick-place
  task: place-in-bin
  group: f3
  initial: pick-place/f3/place-in-bin-initial.jpg
  final: pick-place/f3/place-in-bin-arm-final.jpg
  trajectory: pick-place/f3/place-in-bin-arm-trajectory.csv
  objects: [can, bin, mug, sponge]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: dev
- id: pick-place/f3/place-on-shelf
  label: pick-place
  task: place-on-shelf
  group: f3
  initial: pick-place/f3/place-on-shelf-initial.jpg
  final: pick-place/f3/place-on-shelf-final.jpg
  trajectory: pick-place/f3/place-on-shelf-trajectory.csv
  objects: [block, shelf, bottle, book]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: pick-place/f3/place-on-shelf-arm
  label: pick-place
  task: place-on-shelf
  group: f3
  initial: pick-place/f3/place-on-shelf-initial.jpg
  final: pick-place/f3/place-on-shelf-arm-final.jpg
  trajectory: pick-place/f3/place-on-shelf-arm-trajectory.csv
  objects: [block, shelf, bottle, book]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: pick-place/f3/place-on-pad
  label: pick-place
  task: place-on-pad
  group: f3
  initial: pick-place/f3/place-on-pad-initial.jpg
  final: pick-place/f3/place-on-pad-final.jpg
  trajectory: pick-place/f3/place-on-pad-trajectory.csv
  objects: [disc, target-pad, mug]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: pick-place/f3/place-on-pad-arm
  label: pick-place
  task: place-on-pad
  group: f3
  initial: pick-place/f3/place-on-pad-initial.jpg
  final: pick-place/f3/place-on-pad-arm-final.jpg
  trajectory: pick-place/f3/place-on-pad-arm-trajectory.csv
  objects: [disc, target-pad, mug]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: turn/f3/turn-knob
  label: turn
  task: turn-knob
  group: f3
  initial: turn/f3/turn-knob-initial.jpg
  final: turn/f3/turn-knob-final.jpg
  trajectory: turn/f3/turn-knob-trajectory.csv
  objects: [dial-plate, knob, book, mug]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: dev
- id: turn/f3/turn-knob-arm
  label: turn
  task: turn-knob
  group: f3
  initial: turn/f3/turn-knob-initial.jpg
  final: turn/f3/turn-knob-arm-final.jpg
  trajectory: turn/f3/turn-knob-arm-trajectory.csv
  objects: [dial-plate, knob, book, mug]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: dev
- id: turn/f3/turn-faucet
  label: turn
  task: turn-faucet
  group: f3
  initial: turn/f3/turn-faucet-initial.jpg
  final: turn/f3/turn-faucet-final.jpg
  trajectory: turn/f3/turn-faucet-trajectory.csv
  objects: [faucet, faucet-handle, sponge]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: dev
- id: turn/f3/turn-faucet-arm
  label: turn
  task: turn-faucet
  group: f3
  initial: turn/f3/turn-faucet-initial.jpg
  final: turn/f3/turn-faucet-arm-final.jpg
  trajectory: turn/f3/turn-faucet-arm-trajectory.csv
  objects: [faucet, faucet-handle, sponge]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: dev
- id: turn/f3/turn-valve
  label: turn
  task: turn-valve
  group: f3
  initial: turn/f3/turn-valve-initial.jpg
  final: turn/f3/turn-valve-final.jpg
  trajectory: turn/f3/turn-valve-trajectory.csv
  objects: [valve, valve-wheel, mug]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: turn/f3/turn-valve-arm
  label: turn
  task: turn-valve
  group: f3
  initial: turn/f3/turn-valve-initial.jpg
  final: turn/f3/turn-valve-arm-final.jpg
  trajectory: turn/f3/turn-valve-arm-trajectory.csv
  objects: [valve, valve-wheel, mug]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: turn/f3/turn-crank
  label: turn
  task: turn-crank
  group: f3
  initial: turn/f3/turn-crank-initial.jpg
  final: turn/f3/turn-crank-final.jpg
  trajectory: turn/f3/turn-crank-trajectory.csv
  objects: [crank-box, crank, book]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: turn/f3/turn-crank-arm
  label: turn
  task: turn-crank
  group: f3
  initial: turn/f3/turn-crank-initial.jpg
  final: turn/f3/turn-crank-arm-final.jpg
  trajectory: turn/f3/turn-crank-arm-trajectory.csv
  objects: [crank-box, crank, book]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: open/f4/open-drawer
  label: open
  task: open-drawer
  group: f4
  initial: open/f4/open-drawer-initial.jpg
  final: open/f4/open-drawer-final.jpg
  trajectory: open/f4/open-drawer-trajectory.csv
  objects: [cabinet, drawer, sponge]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: dev
- id: open/f4/open-drawer-arm
  label: open
  task: open-drawer
  group: f4
  initial: open/f4/open-drawer-initial.jpg
  final: open/f4/open-drawer-arm-final.jpg
  trajectory: open/f4/open-drawer-arm-trajectory.csv
  objects: [cabinet, drawer, sponge]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: dev
- id: open/f4/open-lid
  label: open
  task: open-lid
  group: f4
  initial: open/f4/open-lid-initial.jpg
  final: open/f4/open-lid-final.jpg
  trajectory: open/f4/open-lid-trajectory.csv
  objects: [box, lid, bottle, mug]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: dev
- id: open/f4/open-lid-arm
  label: open
  task: open-lid
  group: f4
  initial: open/f4/open-lid-initial.jpg
  final: open/f4/open-lid-arm-final.jpg
  trajectory: open/f4/open-lid-arm-trajectory.csv
  objects: [box, lid, bottle, mug]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: dev
- id: open/f4/open-sliding-panel
  label: open
  task: open-sliding-panel
  group: f4
  initial: open/f4/open-sliding-panel-initial.jpg
  final: open/f4/open-sliding-panel-final.jpg
  trajectory: open/f4/open-sliding-panel-trajectory.csv
  objects: [housing, sliding-panel, mug, bottle]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: open/f4/open-sliding-panel-arm
  label: open
  task: open-sliding-panel
  group: f4
  initial: open/f4/open-sliding-panel-initial.jpg
  final: open/f4/open-sliding-panel-arm-final.jpg
  trajectory: open/f4/open-sliding-panel-arm-trajectory.csv
  objects: [housing, sliding-panel, mug, bottle]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: open/f4/open-door
  label: open
  task: open-door
  group: f4
  initial: open/f4/open-door-initial.jpg
  final: open/f4/open-door-final.jpg
  trajectory: open/f4/open-door-trajectory.csv
  objects: [cupboard, door, ball, book]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: open/f4/open-door-arm
  label: open
  task: open-door
  group: f4
  initial: open/f4/open-door-initial.jpg
  final: open/f4/open-door-arm-final.jpg
  trajectory: open/f4/open-door-arm-trajectory.csv
  objects: [cupboard, door, ball, book]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: close/f4/close-drawer
  label: close
  task: close-drawer
  group: f4
  initial: close/f4/close-drawer-initial.jpg
  final: close/f4/close-drawer-final.jpg
  trajectory: close/f4/close-drawer-trajectory.csv
  objects: [cabinet, drawer, mug]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: dev
- id: close/f4/close-drawer-arm
  label: close
  task: close-drawer
  group: f4
  initial: close/f4/close-drawer-initial.jpg
  final: close/f4/close-drawer-arm-final.jpg
  trajectory: close/f4/close-drawer-arm-trajectory.csv
  objects: [cabinet, drawer, mug]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: dev
- id: close/f4/close-lid
  label: close
  task: close-lid
  group: f4
  initial: close/f4/close-lid-initial.jpg
  final: close/f4/close-lid-final.jpg
  trajectory: close/f4/close-lid-trajectory.csv
  objects: [box, lid, bottle]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: dev
- id: close/f4/close-lid-arm
  label: close
  task: close-lid
  group: f4
  initial: close/f4/close-lid-initial.jpg
  final: close/f4/close-lid-arm-final.jpg
  trajectory: close/f4/close-lid-arm-trajectory.csv
  objects: [box, lid, bottle]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: dev
- id: close/f4/close-sliding-panel
  label: close
  task: close-sliding-panel
  group: f4
  initial: close/f4/close-sliding-panel-initial.jpg
  final: close/f4/close-sliding-panel-final.jpg
  trajectory: close/f4/close-sliding-panel-trajectory.csv
  objects: [housing, sliding-panel, book]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: close/f4/close-sliding-panel-arm
  label: close
  task: close-sliding-panel
  group: f4
  initial: close/f4/close-sliding-panel-initial.jpg
  final: close/f4/close-sliding-panel-arm-final.jpg
  trajectory: close/f4/close-sliding-panel-arm-trajectory.csv
  objects: [housing, sliding-panel, book]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: close/f4/close-door
  label: close
  task: close-door
  group: f4
  initial: close/f4/close-door-initial.jpg
  final: close/f4/close-door-final.jpg
  trajectory: close/f4/close-door-trajectory.csv
  objects: [cupboard, door, ball]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: close/f4/close-door-arm
  label: close
  task: close-door
  group: f4
  initial: close/f4/close-door-initial.jpg
  final: close/f4/close-door-arm-final.jpg
  trajectory: close/f4/close-door-arm-trajectory.csv
  objects: [cupboard, door, ball]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: push/f4/push-cube
  label: push
  task: push-cube
  group: f4
  initial: push/f4/push-cube-initial.jpg
  final: push/f4/push-cube-final.jpg
  trajectory: push/f4/push-cube-trajectory.csv
  objects: [cube, mug]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: dev
- id: push/f4/push-cube-arm
  label: push
  task: push-cube
  group: f4
  initial: push/f4/push-cube-initial.jpg
  final: push/f4/push-cube-arm-final.jpg
  trajectory: push/f4/push-cube-arm-trajectory.csv
  objects: [cube, mug]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: dev
- id: push/f4/push-puck
  label: push
  task: push-puck
  group: f4
  initial: push/f4/push-puck-initial.jpg
  final: push/f4/push-puck-final.jpg
  trajectory: push/f4/push-puck-trajectory.csv
  objects: [puck, book]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: dev
- id: push/f4/push-puck-arm
  label: push
  task: push-puck
  group: f4
  initial: push/f4/push-puck-initial.jpg
  final: push/f4/push-puck-arm-final.jpg
  trajectory: push/f4/push-puck-arm-trajectory.csv
  objects: [puck, book]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: dev
- id: push/f4/push-bar
  label: push
  task: push-bar
  group: f4
  initial: push/f4/push-bar-initial.jpg
  final: push/f4/push-bar-final.jpg
  trajectory: push/f4/push-bar-trajectory.csv
  objects: [bar, ball]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: push/f4/push-bar-arm
  label: push
  task: push-bar
  group: f4
  initial: push/f4/push-bar-initial.jpg
  final: push/f4/push-bar-arm-final.jpg
  trajectory: push/f4/push-bar-arm-trajectory.csv
  objects: [bar, ball]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: push/f4/push-box-to-corner
  label: push
  task: push-box-to-corner
  group: f4
  initial: push/f4/push-box-to-corner-initial.jpg
  final: push/f4/push-box-to-corner-final.jpg
  trajectory: push/f4/push-box-to-corner-trajectory.csv
  objects: [box, corner-walls, mug]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: push/f4/push-box-to-corner-arm
  label: push
  task: push-box-to-corner
  group: f4
  initial: push/f4/push-box-to-corner-initial.jpg
  final: push/f4/push-box-to-corner-arm-final.jpg
  trajectory: push/f4/push-box-to-corner-arm-trajectory.csv
  objects: [box, corner-walls, mug]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: press/f4/press-side-button
  label: press
  task: press-side-button
  group: f4
  initial: press/f4/press-side-button-initial.jpg
  final: press/f4/press-side-button-final.jpg
  trajectory: press/f4/press-side-button-trajectory.csv
  objects: [button-box, button, book]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: dev
- id: press/f4/press-side-button-arm
  label: press
  task: press-side-button
  group: f4
  initial: press/f4/press-side-button-initial.jpg
  final: press/f4/press-side-button-arm-final.jpg
  trajectory: press/f4/press-side-button-arm-trajectory.csv
  objects: [button-box, button, book]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: dev
- id: press/f4/press-console-button
  label: press
  task: press-console-button
  group: f4
  initial: press/f4/press-console-button-initial.jpg
  final: press/f4/press-console-button-final.jpg
  trajectory: press/f4/press-console-button-trajectory.csv
  objects: [console, button, book, mug]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: dev
- id: press/f4/press-console-button-arm
  label: press
  task: press-console-button
  group: f4
  initial: press/f4/press-console-button-initial.jpg
  final: press/f4/press-console-button-arm-final.jpg
  trajectory: press/f4/press-console-button-arm-trajectory.csv
  objects: [console, button, book, mug]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: dev
- id: press/f4/press-rocker
  label: press
  task: press-rocker
  group: f4
  initial: press/f4/press-rocker-initial.jpg
  final: press/f4/press-rocker-final.jpg
  trajectory: press/f4/press-rocker-trajectory.csv
  objects: [switch-box, rocker, sponge, ball]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: press/f4/press-rocker-arm
  label: press
  task: press-rocker
  group: f4
  initial: press/f4/press-rocker-initial.jpg
  final: press/f4/press-rocker-arm-final.jpg
  trajectory: press/f4/press-rocker-arm-trajectory.csv
  objects: [switch-box, rocker, sponge, ball]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: press/f4/press-lever
  label: press
  task: press-lever
  group: f4
  initial: press/f4/press-lever-initial.jpg
  final: press/f4/press-lever-final.jpg
  trajectory: press/f4/press-lever-trajectory.csv
  objects: [lever-base, lever, ball]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: press/f4/press-lever-arm
  label: press
  task: press-lever
  group: f4
  initial: press/f4/press-lever-initial.jpg
  final: press/f4/press-lever-arm-final.jpg
  trajectory: press/f4/press-lever-arm-trajectory.csv
  objects: [lever-base, lever, ball]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: pick-place/f4/place-on-plate
  label: pick-place
  task: place-on-plate
  group: f4
  initial: pick-place/f4/place-on-plate-initial.jpg
  final: pick-place/f4/place-on-plate-final.jpg
  trajectory: pick-place/f4/place-on-plate-trajectory.csv
  objects: [cube, plate, ball]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: dev
- id: pick-place/f4/place-on-plate-arm
  label: pick-place
  task: place-on-plate
  group: f4
  initial: pick-place/f4/place-on-plate-initial.jpg
  final: pick-place/f4/place-on-plate-arm-final.jpg
  trajectory: pick-place/f4/place-on-plate-arm-trajectory.csv
  objects: [cube, plate, ball]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: dev
- id: pick-place/f4/place-in-bin
  label: pick-place
  task: place-in-bin
  group: f4
  initial: pick-place/f4/place-in-bin-initial.jpg
  final: pick-place/f4/place-in-bin-final.jpg
  trajectory: pick-place/f4/place-in-bin-trajectory.csv
  objects: [can, bin, mug]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: dev
- id: pick-place/f4/place-in-bin-arm
  label: pick-place
  task: place-in-bin
  group: f4
  initial: pick-place/f4/place-in-bin-initial.jpg
  final: pick-place/f4/place-in-bin-arm-final.jpg
  trajectory: pick-place/f4/place-in-bin-arm-trajectory.csv
  objects: [can, bin, mug]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: dev
- id: pick-place/f4/place-on-shelf
  label: pick-place
  task: place-on-shelf
  group: f4
  initial: pick-place/f4/place-on-shelf-initial.jpg
  final: pick-place/f4/place-on-shelf-final.jpg
  trajectory: pick-place/f4/place-on-shelf-trajectory.csv
  objects: [block, shelf, bottle]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: pick-place/f4/place-on-shelf-arm
  label: pick-place
  task: place-on-shelf
  group: f4
  initial: pick-place/f4/place-on-shelf-initial.jpg
  final: pick-place/f4/place-on-shelf-arm-final.jpg
  trajectory: pick-place/f4/place-on-shelf-arm-trajectory.csv
  objects: [block, shelf, bottle]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: pick-place/f4/place-on-pad
  label: pick-place
  task: place-on-pad
  group: f4
  initial: pick-place/f4/place-on-pad-initial.jpg
  final: pick-place/f4/place-on-pad-final.jpg
  trajectory: pick-place/f4/place-on-pad-trajectory.csv
  objects: [disc, target-pad, bottle, book]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: pick-place/f4/place-on-pad-arm
  label: pick-place
  task: place-on-pad
  group: f4
  initial: pick-place/f4/place-on-pad-initial.jpg
  final: pick-place/f4/place-on-pad-arm-final.jpg
  trajectory: pick-place/f4/place-on-pad-arm-trajectory.csv
  objects: [disc, target-pad, bottle, book]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: turn/f4/turn-knob
  label: turn
  task: turn-knob
  group: f4
  initial: turn/f4/turn-knob-initial.jpg
  final: turn/f4/turn-knob-final.jpg
  trajectory: turn/f4/turn-knob-trajectory.csv
  objects: [dial-plate, knob, mug]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: dev
- id: turn/f4/turn-knob-arm
  label: turn
  task: turn-knob
  group: f4
  initial: turn/f4/turn-knob-initial.jpg
  final: turn/f4/turn-knob-arm-final.jpg
  trajectory: turn/f4/turn-knob-arm-trajectory.csv
  objects: [dial-plate, knob, mug]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: dev
- id: turn/f4/turn-faucet
  label: turn
  task: turn-faucet
  group: f4
  initial: turn/f4/turn-faucet-initial.jpg
  final: turn/f4/turn-faucet-final.jpg
  trajectory: turn/f4/turn-faucet-trajectory.csv
  objects: [faucet, faucet-handle, bottle, mug]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: dev
- id: turn/f4/turn-faucet-arm
  label: turn
  task: turn-faucet
  group: f4
  initial: turn/f4/turn-faucet-initial.jpg
  final: turn/f4/turn-faucet-arm-final.jpg
  trajectory: turn/f4/turn-faucet-arm-trajectory.csv
  objects: [faucet, faucet-handle, bottle, mug]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: dev
- id: turn/f4/turn-valve
  label: turn
  task: turn-valve
  group: f4
  initial: turn/f4/turn-valve-initial.jpg
  final: turn/f4/turn-valve-final.jpg
  trajectory: turn/f4/turn-valve-trajectory.csv
  objects: [valve, valve-wheel, sponge, bottle]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: turn/f4/turn-valve-arm
  label: turn
  task: turn-valve
  group: f4
  initial: turn/f4/turn-valve-initial.jpg
  final: turn/f4/turn-valve-arm-final.jpg
  trajectory: turn/f4/turn-valve-arm-trajectory.csv
  objects: [valve, valve-wheel, sponge, bottle]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: turn/f4/turn-crank
  label: turn
  task: turn-crank
  group: f4
  initial: turn/f4/turn-crank-initial.jpg
  final: turn/f4/turn-crank-final.jpg
  trajectory: turn/f4/turn-crank-trajectory.csv
  objects: [crank-box, crank, sponge, mug]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: turn/f4/turn-crank-arm
  label: turn
  task: turn-crank
  group: f4
  initial: turn/f4/turn-crank-initial.jpg
  final: turn/f4/turn-crank-arm-final.jpg
  trajectory: turn/f4/turn-crank-arm-trajectory.csv
  objects: [crank-box, crank, sponge, mug]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: open/f5/open-drawer
  label: open
  task: open-drawer
  group: f5
  initial: open/f5/open-drawer-initial.jpg
  final: open/f5/open-drawer-final.jpg
  trajectory: open/f5/open-drawer-trajectory.csv
  objects: [cabinet, drawer, book, bottle]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: open/f5/open-drawer-arm
  label: open
  task: open-drawer
  group: f5
  initial: open/f5/open-drawer-initial.jpg
  final: open/f5/open-drawer-arm-final.jpg
  trajectory: open/f5/open-drawer-arm-trajectory.csv
  objects: [cabinet, drawer, book, bottle]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: open/f5/open-lid
  label: open
  task: open-lid
  group: f5
  initial: open/f5/open-lid-initial.jpg
  final: open/f5/open-lid-final.jpg
  trajectory: open/f5/open-lid-trajectory.csv
  objects: [box, lid, ball, book]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: open/f5/open-lid-arm
  label: open
  task: open-lid
  group: f5
  initial: open/f5/open-lid-initial.jpg
  final: open/f5/open-lid-arm-final.jpg
  trajectory: open/f5/open-lid-arm-trajectory.csv
  objects: [box, lid, ball, book]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: open/f5/open-sliding-panel
  label: open
  task: open-sliding-panel
  group: f5
  initial: open/f5/open-sliding-panel-initial.jpg
  final: open/f5/open-sliding-panel-final.jpg
  trajectory: open/f5/open-sliding-panel-trajectory.csv
  objects: [housing, sliding-panel, ball, mug]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: open/f5/open-sliding-panel-arm
  label: open
  task: open-sliding-panel
  group: f5
  initial: open/f5/open-sliding-panel-initial.jpg
  final: open/f5/open-sliding-panel-arm-final.jpg
  trajectory: open/f5/open-sliding-panel-arm-trajectory.csv
  objects: [housing, sliding-panel, ball, mug]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: open/f5/open-door
  label: open
  task: open-door
  group: f5
  initial: open/f5/open-door-initial.jpg
  final: open/f5/open-door-final.jpg
  trajectory: open/f5/open-door-trajectory.csv
  objects: [cupboard, door, bottle, mug]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: open/f5/open-door-arm
  label: open
  task: open-door
  group: f5
  initial: open/f5/open-door-initial.jpg
  final: open/f5/open-door-arm-final.jpg
  trajectory: open/f5/open-door-arm-trajectory.csv
  objects: [cupboard, door, bottle, mug]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: close/f5/close-drawer
  label: close
  task: close-drawer
  group: f5
  initial: close/f5/close-drawer-initial.jpg
  final: close/f5/close-drawer-final.jpg
  trajectory: close/f5/close-drawer-trajectory.csv
  objects: [cabinet, drawer, book, sponge]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: close/f5/close-drawer-arm
  label: close
  task: close-drawer
  group: f5
  initial: close/f5/close-drawer-initial.jpg
  final: close/f5/close-drawer-arm-final.jpg
  trajectory: close/f5/close-drawer-arm-trajectory.csv
  objects: [cabinet, drawer, book, sponge]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: close/f5/close-lid
  label: close
  task: close-lid
  group: f5
  initial: close/f5/close-lid-initial.jpg
  final: close/f5/close-lid-final.jpg
  trajectory: close/f5/close-lid-trajectory.csv
  objects: [box, lid, mug, sponge]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: close/f5/close-lid-arm
  label: close
  task: close-lid
  group: f5
  initial: close/f5/close-lid-initial.jpg
  final: close/f5/close-lid-arm-final.jpg
  trajectory: close/f5/close-lid-arm-trajectory.csv
  objects: [box, lid, mug, sponge]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: close/f5/close-sliding-panel
  label: close
  task: close-sliding-panel
  group: f5
  initial: close/f5/close-sliding-panel-initial.jpg
  final: close/f5/close-sliding-panel-final.jpg
  trajectory: close/f5/close-sliding-panel-trajectory.csv
  objects: [housing, sliding-panel, ball]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: close/f5/close-sliding-panel-arm
  label: close
  task: close-sliding-panel
  group: f5
  initial: close/f5/close-sliding-panel-initial.jpg
  final: close/f5/close-sliding-panel-arm-final.jpg
  trajectory: close/f5/close-sliding-panel-arm-trajectory.csv
  objects: [housing, sliding-panel, ball]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: close/f5/close-door
  label: close
  task: close-door
  group: f5
  initial: close/f5/close-door-initial.jpg
  final: close/f5/close-door-final.jpg
  trajectory: close/f5/close-door-trajectory.csv
  objects: [cupboard, door, book, ball]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: close/f5/close-door-arm
  label: close
  task: close-door
  group: f5
  initial: close/f5/close-door-initial.jpg
  final: close/f5/close-door-arm-final.jpg
  trajectory: close/f5/close-door-arm-trajectory.csv
  objects: [cupboard, door, book, ball]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: push/f5/push-cube
  label: push
  task: push-cube
  group: f5
  initial: push/f5/push-cube-initial.jpg
  final: push/f5/push-cube-final.jpg
  trajectory: push/f5/push-cube-trajectory.csv
  objects: [cube, bottle, ball]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: push/f5/push-cube-arm
  label: push
  task: push-cube
  group: f5
  initial: push/f5/push-cube-initial.jpg
  final: push/f5/push-cube-arm-final.jpg
  trajectory: push/f5/push-cube-arm-trajectory.csv
  objects: [cube, bottle, ball]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: push/f5/push-puck
  label: push
  task: push-puck
  group: f5
  initial: push/f5/push-puck-initial.jpg
  final: push/f5/push-puck-final.jpg
  trajectory: push/f5/push-puck-trajectory.csv
  objects: [puck, mug]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: push/f5/push-puck-arm
  label: push
  task: push-puck
  group: f5
  initial: push/f5/push-puck-initial.jpg
  final: push/f5/push-puck-arm-final.jpg
  trajectory: push/f5/push-puck-arm-trajectory.csv
  objects: [puck, mug]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: push/f5/push-bar
  label: push
  task: push-bar
  group: f5
  initial: push/f5/push-bar-initial.jpg
  final: push/f5/push-bar-final.jpg
  trajectory: push/f5/push-bar-trajectory.csv
  objects: [bar, mug]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: push/f5/push-bar-arm
  label: push
  task: push-bar
  group: f5
  initial: push/f5/push-bar-initial.jpg
  final: push/f5/push-bar-arm-final.jpg
  trajectory: push/f5/push-bar-arm-trajectory.csv
  objects: [bar, mug]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: push/f5/push-box-to-corner
  label: push
  task: push-box-to-corner
  group: f5
  initial: push/f5/push-box-to-corner-initial.jpg
  final: push/f5/push-box-to-corner-final.jpg
  trajectory: push/f5/push-box-to-corner-trajectory.csv
  objects: [box, corner-walls, book]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: push/f5/push-box-to-corner-arm
  label: push
  task: push-box-to-corner
  group: f5
  initial: push/f5/push-box-to-corner-initial.jpg
  final: push/f5/push-box-to-corner-arm-final.jpg
  trajectory: push/f5/push-box-to-corner-arm-trajectory.csv
  objects: [box, corner-walls, book]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: press/f5/press-side-button
  label: press
  task: press-side-button
  group: f5
  initial: press/f5/press-side-button-initial.jpg
  final: press/f5/press-side-button-final.jpg
  trajectory: press/f5/press-side-button-trajectory.csv
  objects: [button-box, button, bottle, book]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: press/f5/press-side-button-arm
  label: press
  task: press-side-button
  group: f5
  initial: press/f5/press-side-button-initial.jpg
  final: press/f5/press-side-button-arm-final.jpg
  trajectory: press/f5/press-side-button-arm-trajectory.csv
  objects: [button-box, button, bottle, book]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: press/f5/press-console-button
  label: press
  task: press-console-button
  group: f5
  initial: press/f5/press-console-button-initial.jpg
  final: press/f5/press-console-button-final.jpg
  trajectory: press/f5/press-console-button-trajectory.csv
  objects: [console, button, ball, sponge]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: press/f5/press-console-button-arm
  label: press
  task: press-console-button
  group: f5
  initial: press/f5/press-console-button-initial.jpg
  final: press/f5/press-console-button-arm-final.jpg
  trajectory: press/f5/press-console-button-arm-trajectory.csv
  objects: [console, button, ball, sponge]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: press/f5/press-rocker
  label: press
  task: press-rocker
  group: f5
  initial: press/f5/press-rocker-initial.jpg
  final: press/f5/press-rocker-final.jpg
  trajectory: press/f5/press-rocker-trajectory.csv
  objects: [switch-box, rocker, sponge, book]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: press/f5/press-rocker-arm
  label: press
  task: press-rocker
  group: f5
  initial: press/f5/press-rocker-initial.jpg
  final: press/f5/press-rocker-arm-final.jpg
  trajectory: press/f5/press-rocker-arm-trajectory.csv
  objects: [switch-box, rocker, sponge, book]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: press/f5/press-lever
  label: press
  task: press-lever
  group: f5
  initial: press/f5/press-lever-initial.jpg
  final: press/f5/press-lever-final.jpg
  trajectory: press/f5/press-lever-trajectory.csv
  objects: [lever-base, lever, book]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: press/f5/press-lever-arm
  label: press
  task: press-lever
  group: f5
  initial: press/f5/press-lever-initial.jpg
  final: press/f5/press-lever-arm-final.jpg
  trajectory: press/f5/press-lever-arm-trajectory.csv
  objects: [lever-base, lever, book]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: pick-place/f5/place-on-plate
  label: pick-place
  task: place-on-plate
  group: f5
  initial: pick-place/f5/place-on-plate-initial.jpg
  final: pick-place/f5/place-on-plate-final.jpg
  trajectory: pick-place/f5/place-on-plate-trajectory.csv
  objects: [cube, plate, bottle, sponge]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: pick-place/f5/place-on-plate-arm
  label: pick-place
  task: place-on-plate
  group: f5
  initial: pick-place/f5/place-on-plate-initial.jpg
  final: pick-place/f5/place-on-plate-arm-final.jpg
  trajectory: pick-place/f5/place-on-plate-arm-trajectory.csv
  objects: [cube, plate, bottle, sponge]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: pick-place/f5/place-in-bin
  label: pick-place
  task: place-in-bin
  group: f5
  initial: pick-place/f5/place-in-bin-initial.jpg
  final: pick-place/f5/place-in-bin-final.jpg
  trajectory: pick-place/f5/place-in-bin-trajectory.csv
  objects: [can, bin, mug]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: pick-place/f5/place-in-bin-arm
  label: pick-place
  task: place-in-bin
  group: f5
  initial: pick-place/f5/place-in-bin-initial.jpg
  final: pick-place/f5/place-in-bin-arm-final.jpg
  trajectory: pick-place/f5/place-in-bin-arm-trajectory.csv
  objects: [can, bin, mug]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: pick-place/f5/place-on-shelf
  label: pick-place
  task: place-on-shelf
  group: f5
  initial: pick-place/f5/place-on-shelf-initial.jpg
  final: pick-place/f5/place-on-shelf-final.jpg
  trajectory: pick-place/f5/place-on-shelf-trajectory.csv
  objects: [block, shelf, book]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: pick-place/f5/place-on-shelf-arm
  label: pick-place
  task: place-on-shelf
  group: f5
  initial: pick-place/f5/place-on-shelf-initial.jpg
  final: pick-place/f5/place-on-shelf-arm-final.jpg
  trajectory: pick-place/f5/place-on-shelf-arm-trajectory.csv
  objects: [block, shelf, book]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: pick-place/f5/place-on-pad
  label: pick-place
  task: place-on-pad
  group: f5
  initial: pick-place/f5/place-on-pad-initial.jpg
  final: pick-place/f5/place-on-pad-final.jpg
  trajectory: pick-place/f5/place-on-pad-trajectory.csv
  objects: [disc, target-pad, ball, book]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: pick-place/f5/place-on-pad-arm
  label: pick-place
  task: place-on-pad
  group: f5
  initial: pick-place/f5/place-on-pad-initial.jpg
  final: pick-place/f5/place-on-pad-arm-final.jpg
  trajectory: pick-place/f5/place-on-pad-arm-trajectory.csv
  objects: [disc, target-pad, ball, book]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: turn/f5/turn-knob
  label: turn
  task: turn-knob
  group: f5
  initial: turn/f5/turn-knob-initial.jpg
  final: turn/f5/turn-knob-final.jpg
  trajectory: turn/f5/turn-knob-trajectory.csv
  objects: [dial-plate, knob, bottle, ball]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: turn/f5/turn-knob-arm
  label: turn
  task: turn-knob
  group: f5
  initial: turn/f5/turn-knob-initial.jpg
  final: turn/f5/turn-knob-arm-final.jpg
  trajectory: turn/f5/turn-knob-arm-trajectory.csv
  objects: [dial-plate, knob, bottle, ball]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: turn/f5/turn-faucet
  label: turn
  task: turn-faucet
  group: f5
  initial: turn/f5/turn-faucet-initial.jpg
  final: turn/f5/turn-faucet-final.jpg
  trajectory: turn/f5/turn-faucet-trajectory.csv
  objects: [faucet, faucet-handle, mug]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: turn/f5/turn-faucet-arm
  label: turn
  task: turn-faucet
  group: f5
  initial: turn/f5/turn-faucet-initial.jpg
  final: turn/f5/turn-faucet-arm-final.jpg
  trajectory: turn/f5/turn-faucet-arm-trajectory.csv
  objects: [faucet, faucet-handle, mug]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: turn/f5/turn-valve
  label: turn
  task: turn-valve
  group: f5
  initial: turn/f5/turn-valve-initial.jpg
  final: turn/f5/turn-valve-final.jpg
  trajectory: turn/f5/turn-valve-trajectory.csv
  objects: [valve, valve-wheel, mug, bottle]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: turn/f5/turn-valve-arm
  label: turn
  task: turn-valve
  group: f5
  initial: turn/f5/turn-valve-initial.jpg
  final: turn/f5/turn-valve-arm-final.jpg
  trajectory: turn/f5/turn-valve-arm-trajectory.csv
  objects: [valve, valve-wheel, mug, bottle]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: turn/f5/turn-crank
  label: turn
  task: turn-crank
  group: f5
  initial: turn/f5/turn-crank-initial.jpg
  final: turn/f5/turn-crank-final.jpg
  trajectory: turn/f5/turn-crank-trajectory.csv
  objects: [crank-box, crank, sponge, ball]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: turn/f5/turn-crank-arm
  label: turn
  task: turn-crank
  group: f5
  initial: turn/f5/turn-crank-initial.jpg
  final: turn/f5/turn-crank-arm-final.jpg
  trajectory: turn/f5/turn-crank-arm-trajectory.csv
  objects: [crank-box, crank, sponge, ball]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: open/f6/open-drawer
  label: open
  task: open-drawer
  group: f6
  initial: open/f6/open-drawer-initial.jpg
  final: open/f6/open-drawer-final.jpg
  trajectory: open/f6/open-drawer-trajectory.csv
  objects: [cabinet, drawer, mug]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: open/f6/open-drawer-arm
  label: open
  task: open-drawer
  group: f6
  initial: open/f6/open-drawer-initial.jpg
  final: open/f6/open-drawer-arm-final.jpg
  trajectory: open/f6/open-drawer-arm-trajectory.csv
  objects: [cabinet, drawer, mug]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: open/f6/open-lid
  label: open
  task: open-lid
  group: f6
  initial: open/f6/open-lid-initial.jpg
  final: open/f6/open-lid-final.jpg
  trajectory: open/f6/open-lid-trajectory.csv
  objects: [box, lid, mug]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: open/f6/open-lid-arm
  label: open
  task: open-lid
  group: f6
  initial: open/f6/open-lid-initial.jpg
  final: open/f6/open-lid-arm-final.jpg
  trajectory: open/f6/open-lid-arm-trajectory.csv
  objects: [box, lid, mug]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: open/f6/open-sliding-panel
  label: open
  task: open-sliding-panel
  group: f6
  initial: open/f6/open-sliding-panel-initial.jpg
  final: open/f6/open-sliding-panel-final.jpg
  trajectory: open/f6/open-sliding-panel-trajectory.csv
  objects: [housing, sliding-panel, sponge, book]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: open/f6/open-sliding-panel-arm
  label: open
  task: open-sliding-panel
  group: f6
  initial: open/f6/open-sliding-panel-initial.jpg
  final: open/f6/open-sliding-panel-arm-final.jpg
  trajectory: open/f6/open-sliding-panel-arm-trajectory.csv
  objects: [housing, sliding-panel, sponge, book]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: open/f6/open-door
  label: open
  task: open-door
  group: f6
  initial: open/f6/open-door-initial.jpg
  final: open/f6/open-door-final.jpg
  trajectory: open/f6/open-door-trajectory.csv
  objects: [cupboard, door, book, ball]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: open/f6/open-door-arm
  label: open
  task: open-door
  group: f6
  initial: open/f6/open-door-initial.jpg
  final: open/f6/open-door-arm-final.jpg
  trajectory: open/f6/open-door-arm-trajectory.csv
  objects: [cupboard, door, book, ball]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: close/f6/close-drawer
  label: close
  task: close-drawer
  group: f6
  initial: close/f6/close-drawer-initial.jpg
  final: close/f6/close-drawer-final.jpg
  trajectory: close/f6/close-drawer-trajectory.csv
  objects: [cabinet, drawer, mug]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: close/f6/close-drawer-arm
  label: close
  task: close-drawer
  group: f6
  initial: close/f6/close-drawer-initial.jpg
  final: close/f6/close-drawer-arm-final.jpg
  trajectory: close/f6/close-drawer-arm-trajectory.csv
  objects: [cabinet, drawer, mug]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: close/f6/close-lid
  label: close
  task: close-lid
  group: f6
  initial: close/f6/close-lid-initial.jpg
  final: close/f6/close-lid-final.jpg
  trajectory: close/f6/close-lid-trajectory.csv
  objects: [box, lid, sponge, bottle]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: close/f6/close-lid-arm
  label: close
  task: close-lid
  group: f6
  initial: close/f6/close-lid-initial.jpg
  final: close/f6/close-lid-arm-final.jpg
  trajectory: close/f6/close-lid-arm-trajectory.csv
  objects: [box, lid, sponge, bottle]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: close/f6/close-sliding-panel
  label: close
  task: close-sliding-panel
  group: f6
  initial: close/f6/close-sliding-panel-initial.jpg
  final: close/f6/close-sliding-panel-final.jpg
  trajectory: close/f6/close-sliding-panel-trajectory.csv
  objects: [housing, sliding-panel, sponge]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: close/f6/close-sliding-panel-arm
  label: close
  task: close-sliding-panel
  group: f6
  initial: close/f6/close-sliding-panel-initial.jpg
  final: close/f6/close-sliding-panel-arm-final.jpg
  trajectory: close/f6/close-sliding-panel-arm-trajectory.csv
  objects: [housing, sliding-panel, sponge]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: close/f6/close-door
  label: close
  task: close-door
  group: f6
  initial: close/f6/close-door-initial.jpg
  final: close/f6/close-door-final.jpg
  trajectory: close/f6/close-door-trajectory.csv
  objects: [cupboard, door, mug]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: close/f6/close-door-arm
  label: close
  task: close-door
  group: f6
  initial: close/f6/close-door-initial.jpg
  final: close/f6/close-door-arm-final.jpg
  trajectory: close/f6/close-door-arm-trajectory.csv
  objects: [cupboard, door, mug]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: push/f6/push-cube
  label: push
  task: push-cube
  group: f6
  initial: push/f6/push-cube-initial.jpg
  final: push/f6/push-cube-final.jpg
  trajectory: push/f6/push-cube-trajectory.csv
  objects: [cube, book]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: push/f6/push-cube-arm
  label: push
  task: push-cube
  group: f6
  initial: push/f6/push-cube-initial.jpg
  final: push/f6/push-cube-arm-final.jpg
  trajectory: push/f6/push-cube-arm-trajectory.csv
  objects: [cube, book]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: push/f6/push-puck
  label: push
  task: push-puck
  group: f6
  initial: push/f6/push-puck-initial.jpg
  final: push/f6/push-puck-final.jpg
  trajectory: push/f6/push-puck-trajectory.csv
  objects: [puck, mug]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: push/f6/push-puck-arm
  label: push
  task: push-puck
  group: f6
  initial: push/f6/push-puck-initial.jpg
  final: push/f6/push-puck-arm-final.jpg
  trajectory: push/f6/push-puck-arm-trajectory.csv
  objects: [puck, mug]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: push/f6/push-bar
  label: push
  task: push-bar
  group: f6
  initial: push/f6/push-bar-initial.jpg
  final: push/f6/push-bar-final.jpg
  trajectory: push/f6/push-bar-trajectory.csv
  objects: [bar, ball, sponge]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: push/f6/push-bar-arm
  label: push
  task: push-bar
  group: f6
  initial: push/f6/push-bar-initial.jpg
  final: push/f6/push-bar-arm-final.jpg
  trajectory: push/f6/push-bar-arm-trajectory.csv
  objects: [bar, ball, sponge]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: push/f6/push-box-to-corner
  label: push
  task: push-box-to-corner
  group: f6
  initial: push/f6/push-box-to-corner-initial.jpg
  final: push/f6/push-box-to-corner-final.jpg
  trajectory: push/f6/push-box-to-corner-trajectory.csv
  objects: [box, corner-walls, bottle]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: push/f6/push-box-to-corner-arm
  label: push
  task: push-box-to-corner
  group: f6
  initial: push/f6/push-box-to-corner-initial.jpg
  final: push/f6/push-box-to-corner-arm-final.jpg
  trajectory: push/f6/push-box-to-corner-arm-trajectory.csv
  objects: [box, corner-walls, bottle]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: press/f6/press-side-button
  label: press
  task: press-side-button
  group: f6
  initial: press/f6/press-side-button-initial.jpg
  final: press/f6/press-side-button-final.jpg
  trajectory: press/f6/press-side-button-trajectory.csv
  objects: [button-box, button, book, sponge]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: press/f6/press-side-button-arm
  label: press
  task: press-side-button
  group: f6
  initial: press/f6/press-side-button-initial.jpg
  final: press/f6/press-side-button-arm-final.jpg
  trajectory: press/f6/press-side-button-arm-trajectory.csv
  objects: [button-box, button, book, sponge]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: press/f6/press-console-button
  label: press
  task: press-console-button
  group: f6
  initial: press/f6/press-console-button-initial.jpg
  final: press/f6/press-console-button-final.jpg
  trajectory: press/f6/press-console-button-trajectory.csv
  objects: [console, button, sponge]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: press/f6/press-console-button-arm
  label: press
  task: press-console-button
  group: f6
  initial: press/f6/press-console-button-initial.jpg
  final: press/f6/press-console-button-arm-final.jpg
  trajectory: press/f6/press-console-button-arm-trajectory.csv
  objects: [console, button, sponge]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: press/f6/press-rocker
  label: press
  task: press-rocker
  group: f6
  initial: press/f6/press-rocker-initial.jpg
  final: press/f6/press-rocker-final.jpg
  trajectory: press/f6/press-rocker-trajectory.csv
  objects: [switch-box, rocker, book, sponge]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: press/f6/press-rocker-arm
  label: press
  task: press-rocker
  group: f6
  initial: press/f6/press-rocker-initial.jpg
  final: press/f6/press-rocker-arm-final.jpg
  trajectory: press/f6/press-rocker-arm-trajectory.csv
  objects: [switch-box, rocker, book, sponge]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: press/f6/press-lever
  label: press
  task: press-lever
  group: f6
  initial: press/f6/press-lever-initial.jpg
  final: press/f6/press-lever-final.jpg
  trajectory: press/f6/press-lever-trajectory.csv
  objects: [lever-base, lever, book, sponge]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: press/f6/press-lever-arm
  label: press
  task: press-lever
  group: f6
  initial: press/f6/press-lever-initial.jpg
  final: press/f6/press-lever-arm-final.jpg
  trajectory: press/f6/press-lever-arm-trajectory.csv
  objects: [lever-base, lever, book, sponge]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: pick-place/f6/place-on-plate
  label: pick-place
  task: place-on-plate
  group: f6
  initial: pick-place/f6/place-on-plate-initial.jpg
  final: pick-place/f6/place-on-plate-final.jpg
  trajectory: pick-place/f6/place-on-plate-trajectory.csv
  objects: [cube, plate, ball]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: pick-place/f6/place-on-plate-arm
  label: pick-place
  task: place-on-plate
  group: f6
  initial: pick-place/f6/place-on-plate-initial.jpg
  final: pick-place/f6/place-on-plate-arm-final.jpg
  trajectory: pick-place/f6/place-on-plate-arm-trajectory.csv
  objects: [cube, plate, ball]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: pick-place/f6/place-in-bin
  label: pick-place
  task: place-in-bin
  group: f6
  initial: pick-place/f6/place-in-bin-initial.jpg
  final: pick-place/f6/place-in-bin-final.jpg
  trajectory: pick-place/f6/place-in-bin-trajectory.csv
  objects: [can, bin, mug]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: pick-place/f6/place-in-bin-arm
  label: pick-place
  task: place-in-bin
  group: f6
  initial: pick-place/f6/place-in-bin-initial.jpg
  final: pick-place/f6/place-in-bin-arm-final.jpg
  trajectory: pick-place/f6/place-in-bin-arm-trajectory.csv
  objects: [can, bin, mug]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: pick-place/f6/place-on-shelf
  label: pick-place
  task: place-on-shelf
  group: f6
  initial: pick-place/f6/place-on-shelf-initial.jpg
  final: pick-place/f6/place-on-shelf-final.jpg
  trajectory: pick-place/f6/place-on-shelf-trajectory.csv
  objects: [block, shelf, ball, sponge]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: pick-place/f6/place-on-shelf-arm
  label: pick-place
  task: place-on-shelf
  group: f6
  initial: pick-place/f6/place-on-shelf-initial.jpg
  final: pick-place/f6/place-on-shelf-arm-final.jpg
  trajectory: pick-place/f6/place-on-shelf-arm-trajectory.csv
  objects: [block, shelf, ball, sponge]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: pick-place/f6/place-on-pad
  label: pick-place
  task: place-on-pad
  group: f6
  initial: pick-place/f6/place-on-pad-initial.jpg
  final: pick-place/f6/place-on-pad-final.jpg
  trajectory: pick-place/f6/place-on-pad-trajectory.csv
  objects: [disc, target-pad, sponge, book]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: pick-place/f6/place-on-pad-arm
  label: pick-place
  task: place-on-pad
  group: f6
  initial: pick-place/f6/place-on-pad-initial.jpg
  final: pick-place/f6/place-on-pad-arm-final.jpg
  trajectory: pick-place/f6/place-on-pad-arm-trajectory.csv
  objects: [disc, target-pad, sponge, book]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: turn/f6/turn-knob
  label: turn
  task: turn-knob
  group: f6
  initial: turn/f6/turn-knob-initial.jpg
  final: turn/f6/turn-knob-final.jpg
  trajectory: turn/f6/turn-knob-trajectory.csv
  objects: [dial-plate, knob, bottle, mug]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: turn/f6/turn-knob-arm
  label: turn
  task: turn-knob
  group: f6
  initial: turn/f6/turn-knob-initial.jpg
  final: turn/f6/turn-knob-arm-final.jpg
  trajectory: turn/f6/turn-knob-arm-trajectory.csv
  objects: [dial-plate, knob, bottle, mug]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: turn/f6/turn-faucet
  label: turn
  task: turn-faucet
  group: f6
  initial: turn/f6/turn-faucet-initial.jpg
  final: turn/f6/turn-faucet-final.jpg
  trajectory: turn/f6/turn-faucet-trajectory.csv
  objects: [faucet, faucet-handle, bottle]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: turn/f6/turn-faucet-arm
  label: turn
  task: turn-faucet
  group: f6
  initial: turn/f6/turn-faucet-initial.jpg
  final: turn/f6/turn-faucet-arm-final.jpg
  trajectory: turn/f6/turn-faucet-arm-trajectory.csv
  objects: [faucet, faucet-handle, bottle]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: turn/f6/turn-valve
  label: turn
  task: turn-valve
  group: f6
  initial: turn/f6/turn-valve-initial.jpg
  final: turn/f6/turn-valve-final.jpg
  trajectory: turn/f6/turn-valve-trajectory.csv
  objects: [valve, valve-wheel, ball, mug]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: turn/f6/turn-valve-arm
  label: turn
  task: turn-valve
  group: f6
  initial: turn/f6/turn-valve-initial.jpg
  final: turn/f6/turn-valve-arm-final.jpg
  trajectory: turn/f6/turn-valve-arm-trajectory.csv
  objects: [valve, valve-wheel, ball, mug]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: turn/f6/turn-crank
  label: turn
  task: turn-crank
  group: f6
  initial: turn/f6/turn-crank-initial.jpg
  final: turn/f6/turn-crank-final.jpg
  trajectory: turn/f6/turn-crank-trajectory.csv
  objects: [crank-box, crank, book, bottle]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: turn/f6/turn-crank-arm
  label: turn
  task: turn-crank
  group: f6
  initial: turn/f6/turn-crank-initial.jpg
  final: turn/f6/turn-crank-arm-final.jpg
  trajectory: turn/f6/turn-crank-arm-trajectory.csv
  objects: [crank-box, crank, book, bottle]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: open/f7/open-drawer
  label: open
  task: open-drawer
  group: f7
  initial: open/f7/open-drawer-initial.jpg
  final: open/f7/open-drawer-final.jpg
  trajectory: open/f7/open-drawer-trajectory.csv
  objects: [cabinet, drawer, bottle]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: open/f7/open-drawer-arm
  label: open
  task: open-drawer
  group: f7
  initial: open/f7/open-drawer-initial.jpg
  final: open/f7/open-drawer-arm-final.jpg
  trajectory: open/f7/open-drawer-arm-trajectory.csv
  objects: [cabinet, drawer, bottle]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: open/f7/open-lid
  label: open
  task: open-lid
  group: f7
  initial: open/f7/open-lid-initial.jpg
  final: open/f7/open-lid-final.jpg
  trajectory: open/f7/open-lid-trajectory.csv
  objects: [box, lid, ball]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: open/f7/open-lid-arm
  label: open
  task: open-lid
  group: f7
  initial: open/f7/open-lid-initial.jpg
  final: open/f7/open-lid-arm-final.jpg
  trajectory: open/f7/open-lid-arm-trajectory.csv
  objects: [box, lid, ball]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: open/f7/open-sliding-panel
  label: open
  task: open-sliding-panel
  group: f7
  initial: open/f7/open-sliding-panel-initial.jpg
  final: open/f7/open-sliding-panel-final.jpg
  trajectory: open/f7/open-sliding-panel-trajectory.csv
  objects: [housing, sliding-panel, sponge]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: open/f7/open-sliding-panel-arm
  label: open
  task: open-sliding-panel
  group: f7
  initial: open/f7/open-sliding-panel-initial.jpg
  final: open/f7/open-sliding-panel-arm-final.jpg
  trajectory: open/f7/open-sliding-panel-arm-trajectory.csv
  objects: [housing, sliding-panel, sponge]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: open/f7/open-door
  label: open
  task: open-door
  group: f7
  initial: open/f7/open-door-initial.jpg
  final: open/f7/open-door-final.jpg
  trajectory: open/f7/open-door-trajectory.csv
  objects: [cupboard, door, book]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: open/f7/open-door-arm
  label: open
  task: open-door
  group: f7
  initial: open/f7/open-door-initial.jpg
  final: open/f7/open-door-arm-final.jpg
  trajectory: open/f7/open-door-arm-trajectory.csv
  objects: [cupboard, door, book]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: close/f7/close-drawer
  label: close
  task: close-drawer
  group: f7
  initial: close/f7/close-drawer-initial.jpg
  final: close/f7/close-drawer-final.jpg
  trajectory: close/f7/close-drawer-trajectory.csv
  objects: [cabinet, drawer, book, bottle]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: close/f7/close-drawer-arm
  label: close
  task: close-drawer
  group: f7
  initial: close/f7/close-drawer-initial.jpg
  final: close/f7/close-drawer-arm-final.jpg
  trajectory: close/f7/close-drawer-arm-trajectory.csv
  objects: [cabinet, drawer, book, bottle]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: close/f7/close-lid
  label: close
  task: close-lid
  group: f7
  initial: close/f7/close-lid-initial.jpg
  final: close/f7/close-lid-final.jpg
  trajectory: close/f7/close-lid-trajectory.csv
  objects: [box, lid, bottle, book]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: close/f7/close-lid-arm
  label: close
  task: close-lid
  group: f7
  initial: close/f7/close-lid-initial.jpg
  final: close/f7/close-lid-arm-final.jpg
  trajectory: close/f7/close-lid-arm-trajectory.csv
  objects: [box, lid, bottle, book]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: close/f7/close-sliding-panel
  label: close
  task: close-sliding-panel
  group: f7
  initial: close/f7/close-sliding-panel-initial.jpg
  final: close/f7/close-sliding-panel-final.jpg
  trajectory: close/f7/close-sliding-panel-trajectory.csv
  objects: [housing, sliding-panel, sponge, bottle]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: close/f7/close-sliding-panel-arm
  label: close
  task: close-sliding-panel
  group: f7
  initial: close/f7/close-sliding-panel-initial.jpg
  final: close/f7/close-sliding-panel-arm-final.jpg
  trajectory: close/f7/close-sliding-panel-arm-trajectory.csv
  objects: [housing, sliding-panel, sponge, bottle]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: close/f7/close-door
  label: close
  task: close-door
  group: f7
  initial: close/f7/close-door-initial.jpg
  final: close/f7/close-door-final.jpg
  trajectory: close/f7/close-door-trajectory.csv
  objects: [cupboard, door, mug]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: close/f7/close-door-arm
  label: close
  task: close-door
  group: f7
  initial: close/f7/close-door-initial.jpg
  final: close/f7/close-door-arm-final.jpg
  trajectory: close/f7/close-door-arm-trajectory.csv
  objects: [cupboard, door, mug]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: push/f7/push-cube
  label: push
  task: push-cube
  group: f7
  initial: push/f7/push-cube-initial.jpg
  final: push/f7/push-cube-final.jpg
  trajectory: push/f7/push-cube-trajectory.csv
  objects: [cube, mug, bottle]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: push/f7/push-cube-arm
  label: push
  task: push-cube
  group: f7
  initial: push/f7/push-cube-initial.jpg
  final: push/f7/push-cube-arm-final.jpg
  trajectory: push/f7/push-cube-arm-trajectory.csv
  objects: [cube, mug, bottle]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: push/f7/push-puck
  label: push
  task: push-puck
  group: f7
  initial: push/f7/push-puck-initial.jpg
  final: push/f7/push-puck-final.jpg
  trajectory: push/f7/push-puck-trajectory.csv
  objects: [puck, bottle, mug]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: push/f7/push-puck-arm
  label: push
  task: push-puck
  group: f7
  initial: push/f7/push-puck-initial.jpg
  final: push/f7/push-puck-arm-final.jpg
  trajectory: push/f7/push-puck-arm-trajectory.csv
  objects: [puck, bottle, mug]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: push/f7/push-bar
  label: push
  task: push-bar
  group: f7
  initial: push/f7/push-bar-initial.jpg
  final: push/f7/push-bar-final.jpg
  trajectory: push/f7/push-bar-trajectory.csv
  objects: [bar, bottle]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: push/f7/push-bar-arm
  label: push
  task: push-bar
  group: f7
  initial: push/f7/push-bar-initial.jpg
  final: push/f7/push-bar-arm-final.jpg
  trajectory: push/f7/push-bar-arm-trajectory.csv
  objects: [bar, bottle]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: push/f7/push-box-to-corner
  label: push
  task: push-box-to-corner
  group: f7
  initial: push/f7/push-box-to-corner-initial.jpg
  final: push/f7/push-box-to-corner-final.jpg
  trajectory: push/f7/push-box-to-corner-trajectory.csv
  objects: [box, corner-walls, bottle]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: push/f7/push-box-to-corner-arm
  label: push
  task: push-box-to-corner
  group: f7
  initial: push/f7/push-box-to-corner-initial.jpg
  final: push/f7/push-box-to-corner-arm-final.jpg
  trajectory: push/f7/push-box-to-corner-arm-trajectory.csv
  objects: [box, corner-walls, bottle]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: press/f7/press-side-button
  label: press
  task: press-side-button
  group: f7
  initial: press/f7/press-side-button-initial.jpg
  final: press/f7/press-side-button-final.jpg
  trajectory: press/f7/press-side-button-trajectory.csv
  objects: [button-box, button, book]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: press/f7/press-side-button-arm
  label: press
  task: press-side-button
  group: f7
  initial: press/f7/press-side-button-initial.jpg
  final: press/f7/press-side-button-arm-final.jpg
  trajectory: press/f7/press-side-button-arm-trajectory.csv
  objects: [button-box, button, book]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: press/f7/press-console-button
  label: press
  task: press-console-button
  group: f7
  initial: press/f7/press-console-button-initial.jpg
  final: press/f7/press-console-button-final.jpg
  trajectory: press/f7/press-console-button-trajectory.csv
  objects: [console, button, bottle, ball]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: press/f7/press-console-button-arm
  label: press
  task: press-console-button
  group: f7
  initial: press/f7/press-console-button-initial.jpg
  final: press/f7/press-console-button-arm-final.jpg
  trajectory: press/f7/press-console-button-arm-trajectory.csv
  objects: [console, button, bottle, ball]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: press/f7/press-rocker
  label: press
  task: press-rocker
  group: f7
  initial: press/f7/press-rocker-initial.jpg
  final: press/f7/press-rocker-final.jpg
  trajectory: press/f7/press-rocker-trajectory.csv
  objects: [switch-box, rocker, mug, ball]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: press/f7/press-rocker-arm
  label: press
  task: press-rocker
  group: f7
  initial: press/f7/press-rocker-initial.jpg
  final: press/f7/press-rocker-arm-final.jpg
  trajectory: press/f7/press-rocker-arm-trajectory.csv
  objects: [switch-box, rocker, mug, ball]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: press/f7/press-lever
  label: press
  task: press-lever
  group: f7
  initial: press/f7/press-lever-initial.jpg
  final: press/f7/press-lever-final.jpg
  trajectory: press/f7/press-lever-trajectory.csv
  objects: [lever-base, lever, sponge]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: press/f7/press-lever-arm
  label: press
  task: press-lever
  group: f7
  initial: press/f7/press-lever-initial.jpg
  final: press/f7/press-lever-arm-final.jpg
  trajectory: press/f7/press-lever-arm-trajectory.csv
  objects: [lever-base, lever, sponge]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: pick-place/f7/place-on-plate
  label: pick-place
  task: place-on-plate
  group: f7
  initial: pick-place/f7/place-on-plate-initial.jpg
  final: pick-place/f7/place-on-plate-final.jpg
  trajectory: pick-place/f7/place-on-plate-trajectory.csv
  objects: [cube, plate, ball]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: pick-place/f7/place-on-plate-arm
  label: pick-place
  task: place-on-plate
  group: f7
  initial: pick-place/f7/place-on-plate-initial.jpg
  final: pick-place/f7/place-on-plate-arm-final.jpg
  trajectory: pick-place/f7/place-on-plate-arm-trajectory.csv
  objects: [cube, plate, ball]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: pick-place/f7/place-in-bin
  label: pick-place
  task: place-in-bin
  group: f7
  initial: pick-place/f7/place-in-bin-initial.jpg
  final: pick-place/f7/place-in-bin-final.jpg
  trajectory: pick-place/f7/place-in-bin-trajectory.csv
  objects: [can, bin, sponge]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: pick-place/f7/place-in-bin-arm
  label: pick-place
  task: place-in-bin
  group: f7
  initial: pick-place/f7/place-in-bin-initial.jpg
  final: pick-place/f7/place-in-bin-arm-final.jpg
  trajectory: pick-place/f7/place-in-bin-arm-trajectory.csv
  objects: [can, bin, sponge]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: pick-place/f7/place-on-shelf
  label: pick-place
  task: place-on-shelf
  group: f7
  initial: pick-place/f7/place-on-shelf-initial.jpg
  final: pick-place/f7/place-on-shelf-final.jpg
  trajectory: pick-place/f7/place-on-shelf-trajectory.csv
  objects: [block, shelf, sponge]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: pick-place/f7/place-on-shelf-arm
  label: pick-place
  task: place-on-shelf
  group: f7
  initial: pick-place/f7/place-on-shelf-initial.jpg
  final: pick-place/f7/place-on-shelf-arm-final.jpg
  trajectory: pick-place/f7/place-on-shelf-arm-trajectory.csv
  objects: [block, shelf, sponge]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: pick-place/f7/place-on-pad
  label: pick-place
  task: place-on-pad
  group: f7
  initial: pick-place/f7/place-on-pad-initial.jpg
  final: pick-place/f7/place-on-pad-final.jpg
  trajectory: pick-place/f7/place-on-pad-trajectory.csv
  objects: [disc, target-pad, mug, ball]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: pick-place/f7/place-on-pad-arm
  label: pick-place
  task: place-on-pad
  group: f7
  initial: pick-place/f7/place-on-pad-initial.jpg
  final: pick-place/f7/place-on-pad-arm-final.jpg
  trajectory: pick-place/f7/place-on-pad-arm-trajectory.csv
  objects: [disc, target-pad, mug, ball]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: turn/f7/turn-knob
  label: turn
  task: turn-knob
  group: f7
  initial: turn/f7/turn-knob-initial.jpg
  final: turn/f7/turn-knob-final.jpg
  trajectory: turn/f7/turn-knob-trajectory.csv
  objects: [dial-plate, knob, bottle, book]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: turn/f7/turn-knob-arm
  label: turn
  task: turn-knob
  group: f7
  initial: turn/f7/turn-knob-initial.jpg
  final: turn/f7/turn-knob-arm-final.jpg
  trajectory: turn/f7/turn-knob-arm-trajectory.csv
  objects: [dial-plate, knob, bottle, book]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: turn/f7/turn-faucet
  label: turn
  task: turn-faucet
  group: f7
  initial: turn/f7/turn-faucet-initial.jpg
  final: turn/f7/turn-faucet-final.jpg
  trajectory: turn/f7/turn-faucet-trajectory.csv
  objects: [faucet, faucet-handle, book, ball]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: turn/f7/turn-faucet-arm
  label: turn
  task: turn-faucet
  group: f7
  initial: turn/f7/turn-faucet-initial.jpg
  final: turn/f7/turn-faucet-arm-final.jpg
  trajectory: turn/f7/turn-faucet-arm-trajectory.csv
  objects: [faucet, faucet-handle, book, ball]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: turn/f7/turn-valve
  label: turn
  task: turn-valve
  group: f7
  initial: turn/f7/turn-valve-initial.jpg
  final: turn/f7/turn-valve-final.jpg
  trajectory: turn/f7/turn-valve-trajectory.csv
  objects: [valve, valve-wheel, mug]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: turn/f7/turn-valve-arm
  label: turn
  task: turn-valve
  group: f7
  initial: turn/f7/turn-valve-initial.jpg
  final: turn/f7/turn-valve-arm-final.jpg
  trajectory: turn/f7/turn-valve-arm-trajectory.csv
  objects: [valve, valve-wheel, mug]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: turn/f7/turn-crank
  label: turn
  task: turn-crank
  group: f7
  initial: turn/f7/turn-crank-initial.jpg
  final: turn/f7/turn-crank-final.jpg
  trajectory: turn/f7/turn-crank-trajectory.csv
  objects: [crank-box, crank, mug]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: turn/f7/turn-crank-arm
  label: turn
  task: turn-crank
  group: f7
  initial: turn/f7/turn-crank-initial.jpg
  final: turn/f7/turn-crank-arm-final.jpg
  trajectory: turn/f7/turn-crank-arm-trajectory.csv
  objects: [crank-box, crank, mug]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: open/f8/open-drawer
  label: open
  task: open-drawer
  group: f8
  initial: open/f8/open-drawer-initial.jpg
  final: open/f8/open-drawer-final.jpg
  trajectory: open/f8/open-drawer-trajectory.csv
  objects: [cabinet, drawer, ball, sponge]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: open/f8/open-drawer-arm
  label: open
  task: open-drawer
  group: f8
  initial: open/f8/open-drawer-initial.jpg
  final: open/f8/open-drawer-arm-final.jpg
  trajectory: open/f8/open-drawer-arm-trajectory.csv
  objects: [cabinet, drawer, ball, sponge]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: open/f8/open-lid
  label: open
  task: open-lid
  group: f8
  initial: open/f8/open-lid-initial.jpg
  final: open/f8/open-lid-final.jpg
  trajectory: open/f8/open-lid-trajectory.csv
  objects: [box, lid, mug]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: open/f8/open-lid-arm
  label: open
  task: open-lid
  group: f8
  initial: open/f8/open-lid-initial.jpg
  final: open/f8/open-lid-arm-final.jpg
  trajectory: open/f8/open-lid-arm-trajectory.csv
  objects: [box, lid, mug]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: open/f8/open-sliding-panel
  label: open
  task: open-sliding-panel
  group: f8
  initial: open/f8/open-sliding-panel-initial.jpg
  final: open/f8/open-sliding-panel-final.jpg
  trajectory: open/f8/open-sliding-panel-trajectory.csv
  objects: [housing, sliding-panel, ball, bottle]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: open/f8/open-sliding-panel-arm
  label: open
  task: open-sliding-panel
  group: f8
  initial: open/f8/open-sliding-panel-initial.jpg
  final: open/f8/open-sliding-panel-arm-final.jpg
  trajectory: open/f8/open-sliding-panel-arm-trajectory.csv
  objects: [housing, sliding-panel, ball, bottle]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: open/f8/open-door
  label: open
  task: open-door
  group: f8
  initial: open/f8/open-door-initial.jpg
  final: open/f8/open-door-final.jpg
  trajectory: open/f8/open-door-trajectory.csv
  objects: [cupboard, door, sponge, ball]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: open/f8/open-door-arm
  label: open
  task: open-door
  group: f8
  initial: open/f8/open-door-initial.jpg
  final: open/f8/open-door-arm-final.jpg
  trajectory: open/f8/open-door-arm-trajectory.csv
  objects: [cupboard, door, sponge, ball]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: close/f8/close-drawer
  label: close
  task: close-drawer
  group: f8
  initial: close/f8/close-drawer-initial.jpg
  final: close/f8/close-drawer-final.jpg
  trajectory: close/f8/close-drawer-trajectory.csv
  objects: [cabinet, drawer, bottle, sponge]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: close/f8/close-drawer-arm
  label: close
  task: close-drawer
  group: f8
  initial: close/f8/close-drawer-initial.jpg
  final: close/f8/close-drawer-arm-final.jpg
  trajectory: close/f8/close-drawer-arm-trajectory.csv
  objects: [cabinet, drawer, bottle, sponge]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: close/f8/close-lid
  label: close
  task: close-lid
  group: f8
  initial: close/f8/close-lid-initial.jpg
  final: close/f8/close-lid-final.jpg
  trajectory: close/f8/close-lid-trajectory.csv
  objects: [box, lid, ball, sponge]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: close/f8/close-lid-arm
  label: close
  task: close-lid
  group: f8
  initial: close/f8/close-lid-initial.jpg
  final: close/f8/close-lid-arm-final.jpg
  trajectory: close/f8/close-lid-arm-trajectory.csv
  objects: [box, lid, ball, sponge]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: close/f8/close-sliding-panel
  label: close
  task: close-sliding-panel
  group: f8
  initial: close/f8/close-sliding-panel-initial.jpg
  final: close/f8/close-sliding-panel-final.jpg
  trajectory: close/f8/close-sliding-panel-trajectory.csv
  objects: [housing, sliding-panel, ball, bottle]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: close/f8/close-sliding-panel-arm
  label: close
  task: close-sliding-panel
  group: f8
  initial: close/f8/close-sliding-panel-initial.jpg
  final: close/f8/close-sliding-panel-arm-final.jpg
  trajectory: close/f8/close-sliding-panel-arm-trajectory.csv
  objects: [housing, sliding-panel, ball, bottle]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: close/f8/close-door
  label: close
  task: close-door
  group: f8
  initial: close/f8/close-door-initial.jpg
  final: close/f8/close-door-final.jpg
  trajectory: close/f8/close-door-trajectory.csv
  objects: [cupboard, door, ball, sponge]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: close/f8/close-door-arm
  label: close
  task: close-door
  group: f8
  initial: close/f8/close-door-initial.jpg
  final: close/f8/close-door-arm-final.jpg
  trajectory: close/f8/close-door-arm-trajectory.csv
  objects: [cupboard, door, ball, sponge]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: push/f8/push-cube
  label: push
  task: push-cube
  group: f8
  initial: push/f8/push-cube-initial.jpg
  final: push/f8/push-cube-final.jpg
  trajectory: push/f8/push-cube-trajectory.csv
  objects: [cube, bottle]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: push/f8/push-cube-arm
  label: push
  task: push-cube
  group: f8
  initial: push/f8/push-cube-initial.jpg
  final: push/f8/push-cube-arm-final.jpg
  trajectory: push/f8/push-cube-arm-trajectory.csv
  objects: [cube, bottle]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: push/f8/push-puck
  label: push
  task: push-puck
  group: f8
  initial: push/f8/push-puck-initial.jpg
  final: push/f8/push-puck-final.jpg
  trajectory: push/f8/push-puck-trajectory.csv
  objects: [puck, ball]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: push/f8/push-puck-arm
  label: push
  task: push-puck
  group: f8
  initial: push/f8/push-puck-initial.jpg
  final: push/f8/push-puck-arm-final.jpg
  trajectory: push/f8/push-puck-arm-trajectory.csv
  objects: [puck, ball]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: push/f8/push-bar
  label: push
  task: push-bar
  group: f8
  initial: push/f8/push-bar-initial.jpg
  final: push/f8/push-bar-final.jpg
  trajectory: push/f8/push-bar-trajectory.csv
  objects: [bar, mug, bottle]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: push/f8/push-bar-arm
  label: push
  task: push-bar
  group: f8
  initial: push/f8/push-bar-initial.jpg
  final: push/f8/push-bar-arm-final.jpg
  trajectory: push/f8/push-bar-arm-trajectory.csv
  objects: [bar, mug, bottle]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: push/f8/push-box-to-corner
  label: push
  task: push-box-to-corner
  group: f8
  initial: push/f8/push-box-to-corner-initial.jpg
  final: push/f8/push-box-to-corner-final.jpg
  trajectory: push/f8/push-box-to-corner-trajectory.csv
  objects: [box, corner-walls, sponge, mug]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: push/f8/push-box-to-corner-arm
  label: push
  task: push-box-to-corner
  group: f8
  initial: push/f8/push-box-to-corner-initial.jpg
  final: push/f8/push-box-to-corner-arm-final.jpg
  trajectory: push/f8/push-box-to-corner-arm-trajectory.csv
  objects: [box, corner-walls, sponge, mug]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: press/f8/press-side-button
  label: press
  task: press-side-button
  group: f8
  initial: press/f8/press-side-button-initial.jpg
  final: press/f8/press-side-button-final.jpg
  trajectory: press/f8/press-side-button-trajectory.csv
  objects: [button-box, button, sponge]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: press/f8/press-side-button-arm
  label: press
  task: press-side-button
  group: f8
  initial: press/f8/press-side-button-initial.jpg
  final: press/f8/press-side-button-arm-final.jpg
  trajectory: press/f8/press-side-button-arm-trajectory.csv
  objects: [button-box, button, sponge]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: press/f8/press-console-button
  label: press
  task: press-console-button
  group: f8
  initial: press/f8/press-console-button-initial.jpg
  final: press/f8/press-console-button-final.jpg
  trajectory: press/f8/press-console-button-trajectory.csv
  objects: [console, button, bottle]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: press/f8/press-console-button-arm
  label: press
  task: press-console-button
  group: f8
  initial: press/f8/press-console-button-initial.jpg
  final: press/f8/press-console-button-arm-final.jpg
  trajectory: press/f8/press-console-button-arm-trajectory.csv
  objects: [console, button, bottle]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: press/f8/press-rocker
  label: press
  task: press-rocker
  group: f8
  initial: press/f8/press-rocker-initial.jpg
  final: press/f8/press-rocker-final.jpg
  trajectory: press/f8/press-rocker-trajectory.csv
  objects: [switch-box, rocker, sponge, ball]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: press/f8/press-rocker-arm
  label: press
  task: press-rocker
  group: f8
  initial: press/f8/press-rocker-initial.jpg
  final: press/f8/press-rocker-arm-final.jpg
  trajectory: press/f8/press-rocker-arm-trajectory.csv
  objects: [switch-box, rocker, sponge, ball]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: press/f8/press-lever
  label: press
  task: press-lever
  group: f8
  initial: press/f8/press-lever-initial.jpg
  final: press/f8/press-lever-final.jpg
  trajectory: press/f8/press-lever-trajectory.csv
  objects: [lever-base, lever, mug]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: press/f8/press-lever-arm
  label: press
  task: press-lever
  group: f8
  initial: press/f8/press-lever-initial.jpg
  final: press/f8/press-lever-arm-final.jpg
  trajectory: press/f8/press-lever-arm-trajectory.csv
  objects: [lever-base, lever, mug]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: pick-place/f8/place-on-plate
  label: pick-place
  task: place-on-plate
  group: f8
  initial: pick-place/f8/place-on-plate-initial.jpg
  final: pick-place/f8/place-on-plate-final.jpg
  trajectory: pick-place/f8/place-on-plate-trajectory.csv
  objects: [cube, plate, book]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: pick-place/f8/place-on-plate-arm
  label: pick-place
  task: place-on-plate
  group: f8
  initial: pick-place/f8/place-on-plate-initial.jpg
  final: pick-place/f8/place-on-plate-arm-final.jpg
  trajectory: pick-place/f8/place-on-plate-arm-trajectory.csv
  objects: [cube, plate, book]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: pick-place/f8/place-in-bin
  label: pick-place
  task: place-in-bin
  group: f8
  initial: pick-place/f8/place-in-bin-initial.jpg
  final: pick-place/f8/place-in-bin-final.jpg
  trajectory: pick-place/f8/place-in-bin-trajectory.csv
  objects: [can, bin, book, bottle]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: pick-place/f8/place-in-bin-arm
  label: pick-place
  task: place-in-bin
  group: f8
  initial: pick-place/f8/place-in-bin-initial.jpg
  final: pick-place/f8/place-in-bin-arm-final.jpg
  trajectory: pick-place/f8/place-in-bin-arm-trajectory.csv
  objects: [can, bin, book, bottle]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: pick-place/f8/place-on-shelf
  label: pick-place
  task: place-on-shelf
  group: f8
  initial: pick-place/f8/place-on-shelf-initial.jpg
  final: pick-place/f8/place-on-shelf-final.jpg
  trajectory: pick-place/f8/place-on-shelf-trajectory.csv
  objects: [block, shelf, mug, bottle]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: pick-place/f8/place-on-shelf-arm
  label: pick-place
  task: place-on-shelf
  group: f8
  initial: pick-place/f8/place-on-shelf-initial.jpg
  final: pick-place/f8/place-on-shelf-arm-final.jpg
  trajectory: pick-place/f8/place-on-shelf-arm-trajectory.csv
  objects: [block, shelf, mug, bottle]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: pick-place/f8/place-on-pad
  label: pick-place
  task: place-on-pad
  group: f8
  initial: pick-place/f8/place-on-pad-initial.jpg
  final: pick-place/f8/place-on-pad-final.jpg
  trajectory: pick-place/f8/place-on-pad-trajectory.csv
  objects: [disc, target-pad, mug]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: pick-place/f8/place-on-pad-arm
  label: pick-place
  task: place-on-pad
  group: f8
  initial: pick-place/f8/place-on-pad-initial.jpg
  final: pick-place/f8/place-on-pad-arm-final.jpg
  trajectory: pick-place/f8/place-on-pad-arm-trajectory.csv
  objects: [disc, target-pad, mug]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: turn/f8/turn-knob
  label: turn
  task: turn-knob
  group: f8
  initial: turn/f8/turn-knob-initial.jpg
  final: turn/f8/turn-knob-final.jpg
  trajectory: turn/f8/turn-knob-trajectory.csv
  objects: [dial-plate, knob, sponge]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: turn/f8/turn-knob-arm
  label: turn
  task: turn-knob
  group: f8
  initial: turn/f8/turn-knob-initial.jpg
  final: turn/f8/turn-knob-arm-final.jpg
  trajectory: turn/f8/turn-knob-arm-trajectory.csv
  objects: [dial-plate, knob, sponge]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: turn/f8/turn-faucet
  label: turn
  task: turn-faucet
  group: f8
  initial: turn/f8/turn-faucet-initial.jpg
  final: turn/f8/turn-faucet-final.jpg
  trajectory: turn/f8/turn-faucet-trajectory.csv
  objects: [faucet, faucet-handle, ball, bottle]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: turn/f8/turn-faucet-arm
  label: turn
  task: turn-faucet
  group: f8
  initial: turn/f8/turn-faucet-initial.jpg
  final: turn/f8/turn-faucet-arm-final.jpg
  trajectory: turn/f8/turn-faucet-arm-trajectory.csv
  objects: [faucet, faucet-handle, ball, bottle]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: turn/f8/turn-valve
  label: turn
  task: turn-valve
  group: f8
  initial: turn/f8/turn-valve-initial.jpg
  final: turn/f8/turn-valve-final.jpg
  trajectory: turn/f8/turn-valve-trajectory.csv
  objects: [valve, valve-wheel, bottle]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: turn/f8/turn-valve-arm
  label: turn
  task: turn-valve
  group: f8
  initial: turn/f8/turn-valve-initial.jpg
  final: turn/f8/turn-valve-arm-final.jpg
  trajectory: turn/f8/turn-valve-arm-trajectory.csv
  objects: [valve, valve-wheel, bottle]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: turn/f8/turn-crank
  label: turn
  task: turn-crank
  group: f8
  initial: turn/f8/turn-crank-initial.jpg
  final: turn/f8/turn-crank-final.jpg
  trajectory: turn/f8/turn-crank-trajectory.csv
  objects: [crank-box, crank, mug]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: turn/f8/turn-crank-arm
  label: turn
  task: turn-crank
  group: f8
  initial: turn/f8/turn-crank-initial.jpg
  final: turn/f8/turn-crank-arm-final.jpg
  trajectory: turn/f8/turn-crank-arm-trajectory.csv
  objects: [crank-box, crank, mug]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: open/f9/open-drawer
  label: open
  task: open-drawer
  group: f9
  initial: open/f9/open-drawer-initial.jpg
  final: open/f9/open-drawer-final.jpg
  trajectory: open/f9/open-drawer-trajectory.csv
  objects: [cabinet, drawer, bottle, mug]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: open/f9/open-drawer-arm
  label: open
  task: open-drawer
  group: f9
  initial: open/f9/open-drawer-initial.jpg
  final: open/f9/open-drawer-arm-final.jpg
  trajectory: open/f9/open-drawer-arm-trajectory.csv
  objects: [cabinet, drawer, bottle, mug]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: open/f9/open-lid
  label: open
  task: open-lid
  group: f9
  initial: open/f9/open-lid-initial.jpg
  final: open/f9/open-lid-final.jpg
  trajectory: open/f9/open-lid-trajectory.csv
  objects: [box, lid, mug]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: open/f9/open-lid-arm
  label: open
  task: open-lid
  group: f9
  initial: open/f9/open-lid-initial.jpg
  final: open/f9/open-lid-arm-final.jpg
  trajectory: open/f9/open-lid-arm-trajectory.csv
  objects: [box, lid, mug]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: open/f9/open-sliding-panel
  label: open
  task: open-sliding-panel
  group: f9
  initial: open/f9/open-sliding-panel-initial.jpg
  final: open/f9/open-sliding-panel-final.jpg
  trajectory: open/f9/open-sliding-panel-trajectory.csv
  objects: [housing, sliding-panel, sponge, book]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: open/f9/open-sliding-panel-arm
  label: open
  task: open-sliding-panel
  group: f9
  initial: open/f9/open-sliding-panel-initial.jpg
  final: open/f9/open-sliding-panel-arm-final.jpg
  trajectory: open/f9/open-sliding-panel-arm-trajectory.csv
  objects: [housing, sliding-panel, sponge, book]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: open/f9/open-door
  label: open
  task: open-door
  group: f9
  initial: open/f9/open-door-initial.jpg
  final: open/f9/open-door-final.jpg
  trajectory: open/f9/open-door-trajectory.csv
  objects: [cupboard, door, sponge]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: open/f9/open-door-arm
  label: open
  task: open-door
  group: f9
  initial: open/f9/open-door-initial.jpg
  final: open/f9/open-door-arm-final.jpg
  trajectory: open/f9/open-door-arm-trajectory.csv
  objects: [cupboard, door, sponge]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: close/f9/close-drawer
  label: close
  task: close-drawer
  group: f9
  initial: close/f9/close-drawer-initial.jpg
  final: close/f9/close-drawer-final.jpg
  trajectory: close/f9/close-drawer-trajectory.csv
  objects: [cabinet, drawer, bottle]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: close/f9/close-drawer-arm
  label: close
  task: close-drawer
  group: f9
  initial: close/f9/close-drawer-initial.jpg
  final: close/f9/close-drawer-arm-final.jpg
  trajectory: close/f9/close-drawer-arm-trajectory.csv
  objects: [cabinet, drawer, bottle]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: close/f9/close-lid
  label: close
  task: close-lid
  group: f9
  initial: close/f9/close-lid-initial.jpg
  final: close/f9/close-lid-final.jpg
  trajectory: close/f9/close-lid-trajectory.csv
  objects: [box, lid, sponge]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: close/f9/close-lid-arm
  label: close
  task: close-lid
  group: f9
  initial: close/f9/close-lid-initial.jpg
  final: close/f9/close-lid-arm-final.jpg
  trajectory: close/f9/close-lid-arm-trajectory.csv
  objects: [box, lid, sponge]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: close/f9/close-sliding-panel
  label: close
  task: close-sliding-panel
  group: f9
  initial: close/f9/close-sliding-panel-initial.jpg
  final: close/f9/close-sliding-panel-final.jpg
  trajectory: close/f9/close-sliding-panel-trajectory.csv
  objects: [housing, sliding-panel, ball, book]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: close/f9/close-sliding-panel-arm
  label: close
  task: close-sliding-panel
  group: f9
  initial: close/f9/close-sliding-panel-initial.jpg
  final: close/f9/close-sliding-panel-arm-final.jpg
  trajectory: close/f9/close-sliding-panel-arm-trajectory.csv
  objects: [housing, sliding-panel, ball, book]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: close/f9/close-door
  label: close
  task: close-door
  group: f9
  initial: close/f9/close-door-initial.jpg
  final: close/f9/close-door-final.jpg
  trajectory: close/f9/close-door-trajectory.csv
  objects: [cupboard, door, book, sponge]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: close/f9/close-door-arm
  label: close
  task: close-door
  group: f9
  initial: close/f9/close-door-initial.jpg
  final: close/f9/close-door-arm-final.jpg
  trajectory: close/f9/close-door-arm-trajectory.csv
  objects: [cupboard, door, book, sponge]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: push/f9/push-cube
  label: push
  task: push-cube
  group: f9
  initial: push/f9/push-cube-initial.jpg
  final: push/f9/push-cube-final.jpg
  trajectory: push/f9/push-cube-trajectory.csv
  objects: [cube, bottle]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: push/f9/push-cube-arm
  label: push
  task: push-cube
  group: f9
  initial: push/f9/push-cube-initial.jpg
  final: push/f9/push-cube-arm-final.jpg
  trajectory: push/f9/push-cube-arm-trajectory.csv
  objects: [cube, bottle]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: push/f9/push-puck
  label: push
  task: push-puck
  group: f9
  initial: push/f9/push-puck-initial.jpg
  final: push/f9/push-puck-final.jpg
  trajectory: push/f9/push-puck-trajectory.csv
  objects: [puck, sponge, ball]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: push/f9/push-puck-arm
  label: push
  task: push-puck
  group: f9
  initial: push/f9/push-puck-initial.jpg
  final: push/f9/push-puck-arm-final.jpg
  trajectory: push/f9/push-puck-arm-trajectory.csv
  objects: [puck, sponge, ball]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: push/f9/push-bar
  label: push
  task: push-bar
  group: f9
  initial: push/f9/push-bar-initial.jpg
  final: push/f9/push-bar-final.jpg
  trajectory: push/f9/push-bar-trajectory.csv
  objects: [bar, sponge]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: push/f9/push-bar-arm
  label: push
  task: push-bar
  group: f9
  initial: push/f9/push-bar-initial.jpg
  final: push/f9/push-bar-arm-final.jpg
  trajectory: push/f9/push-bar-arm-trajectory.csv
  objects: [bar, sponge]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: push/f9/push-box-to-corner
  label: push
  task: push-box-to-corner
  group: f9
  initial: push/f9/push-box-to-corner-initial.jpg
  final: push/f9/push-box-to-corner-final.jpg
  trajectory: push/f9/push-box-to-corner-trajectory.csv
  objects: [box, corner-walls, sponge, mug]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: push/f9/push-box-to-corner-arm
  label: push
  task: push-box-to-corner
  group: f9
  initial: push/f9/push-box-to-corner-initial.jpg
  final: push/f9/push-box-to-corner-arm-final.jpg
  trajectory: push/f9/push-box-to-corner-arm-trajectory.csv
  objects: [box, corner-walls, sponge, mug]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: press/f9/press-side-button
  label: press
  task: press-side-button
  group: f9
  initial: press/f9/press-side-button-initial.jpg
  final: press/f9/press-side-button-final.jpg
  trajectory: press/f9/press-side-button-trajectory.csv
  objects: [button-box, button, sponge]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: press/f9/press-side-button-arm
  label: press
  task: press-side-button
  group: f9
  initial: press/f9/press-side-button-initial.jpg
  final: press/f9/press-side-button-arm-final.jpg
  trajectory: press/f9/press-side-button-arm-trajectory.csv
  objects: [button-box, button, sponge]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: press/f9/press-console-button
  label: press
  task: press-console-button
  group: f9
  initial: press/f9/press-console-button-initial.jpg
  final: press/f9/press-console-button-final.jpg
  trajectory: press/f9/press-console-button-trajectory.csv
  objects: [console, button, sponge, book]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: press/f9/press-console-button-arm
  label: press
  task: press-console-button
  group: f9
  initial: press/f9/press-console-button-initial.jpg
  final: press/f9/press-console-button-arm-final.jpg
  trajectory: press/f9/press-console-button-arm-trajectory.csv
  objects: [console, button, sponge, book]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: press/f9/press-rocker
  label: press
  task: press-rocker
  group: f9
  initial: press/f9/press-rocker-initial.jpg
  final: press/f9/press-rocker-final.jpg
  trajectory: press/f9/press-rocker-trajectory.csv
  objects: [switch-box, rocker, bottle]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: press/f9/press-rocker-arm
  label: press
  task: press-rocker
  group: f9
  initial: press/f9/press-rocker-initial.jpg
  final: press/f9/press-rocker-arm-final.jpg
  trajectory: press/f9/press-rocker-arm-trajectory.csv
  objects: [switch-box, rocker, bottle]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: press/f9/press-lever
  label: press
  task: press-lever
  group: f9
  initial: press/f9/press-lever-initial.jpg
  final: press/f9/press-lever-final.jpg
  trajectory: press/f9/press-lever-trajectory.csv
  objects: [lever-base, lever, mug, sponge]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: press/f9/press-lever-arm
  label: press
  task: press-lever
  group: f9
  initial: press/f9/press-lever-initial.jpg
  final: press/f9/press-lever-arm-final.jpg
  trajectory: press/f9/press-lever-arm-trajectory.csv
  objects: [lever-base, lever, mug, sponge]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: pick-place/f9/place-on-plate
  label: pick-place
  task: place-on-plate
  group: f9
  initial: pick-place/f9/place-on-plate-initial.jpg
  final: pick-place/f9/place-on-plate-final.jpg
  trajectory: pick-place/f9/place-on-plate-trajectory.csv
  objects: [cube, plate, sponge, mug]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: pick-place/f9/place-on-plate-arm
  label: pick-place
  task: place-on-plate
  group: f9
  initial: pick-place/f9/place-on-plate-initial.jpg
  final: pick-place/f9/place-on-plate-arm-final.jpg
  trajectory: pick-place/f9/place-on-plate-arm-trajectory.csv
  objects: [cube, plate, sponge, mug]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: pick-place/f9/place-in-bin
  label: pick-place
  task: place-in-bin
  group: f9
  initial: pick-place/f9/place-in-bin-initial.jpg
  final: pick-place/f9/place-in-bin-final.jpg
  trajectory: pick-place/f9/place-in-bin-trajectory.csv
  objects: [can, bin, bottle, book]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: pick-place/f9/place-in-bin-arm
  label: pick-place
  task: place-in-bin
  group: f9
  initial: pick-place/f9/place-in-bin-initial.jpg
  final: pick-place/f9/place-in-bin-arm-final.jpg
  trajectory: pick-place/f9/place-in-bin-arm-trajectory.csv
  objects: [can, bin, bottle, book]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: pick-place/f9/place-on-shelf
  label: pick-place
  task: place-on-shelf
  group: f9
  initial: pick-place/f9/place-on-shelf-initial.jpg
  final: pick-place/f9/place-on-shelf-final.jpg
  trajectory: pick-place/f9/place-on-shelf-trajectory.csv
  objects: [block, shelf, ball]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: pick-place/f9/place-on-shelf-arm
  label: pick-place
  task: place-on-shelf
  group: f9
  initial: pick-place/f9/place-on-shelf-initial.jpg
  final: pick-place/f9/place-on-shelf-arm-final.jpg
  trajectory: pick-place/f9/place-on-shelf-arm-trajectory.csv
  objects: [block, shelf, ball]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: pick-place/f9/place-on-pad
  label: pick-place
  task: place-on-pad
  group: f9
  initial: pick-place/f9/place-on-pad-initial.jpg
  final: pick-place/f9/place-on-pad-final.jpg
  trajectory: pick-place/f9/place-on-pad-trajectory.csv
  objects: [disc, target-pad, bottle]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: pick-place/f9/place-on-pad-arm
  label: pick-place
  task: place-on-pad
  group: f9
  initial: pick-place/f9/place-on-pad-initial.jpg
  final: pick-place/f9/place-on-pad-arm-final.jpg
  trajectory: pick-place/f9/place-on-pad-arm-trajectory.csv
  objects: [disc, target-pad, bottle]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: turn/f9/turn-knob
  label: turn
  task: turn-knob
  group: f9
  initial: turn/f9/turn-knob-initial.jpg
  final: turn/f9/turn-knob-final.jpg
  trajectory: turn/f9/turn-knob-trajectory.csv
  objects: [dial-plate, knob, bottle, ball]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: turn/f9/turn-knob-arm
  label: turn
  task: turn-knob
  group: f9
  initial: turn/f9/turn-knob-initial.jpg
  final: turn/f9/turn-knob-arm-final.jpg
  trajectory: turn/f9/turn-knob-arm-trajectory.csv
  objects: [dial-plate, knob, bottle, ball]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: turn/f9/turn-faucet
  label: turn
  task: turn-faucet
  group: f9
  initial: turn/f9/turn-faucet-initial.jpg
  final: turn/f9/turn-faucet-final.jpg
  trajectory: turn/f9/turn-faucet-trajectory.csv
  objects: [faucet, faucet-handle, book]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: turn/f9/turn-faucet-arm
  label: turn
  task: turn-faucet
  group: f9
  initial: turn/f9/turn-faucet-initial.jpg
  final: turn/f9/turn-faucet-arm-final.jpg
  trajectory: turn/f9/turn-faucet-arm-trajectory.csv
  objects: [faucet, faucet-handle, book]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: turn/f9/turn-valve
  label: turn
  task: turn-valve
  group: f9
  initial: turn/f9/turn-valve-initial.jpg
  final: turn/f9/turn-valve-final.jpg
  trajectory: turn/f9/turn-valve-trajectory.csv
  objects: [valve, valve-wheel, bottle]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: turn/f9/turn-valve-arm
  label: turn
  task: turn-valve
  group: f9
  initial: turn/f9/turn-valve-initial.jpg
  final: turn/f9/turn-valve-arm-final.jpg
  trajectory: turn/f9/turn-valve-arm-trajectory.csv
  objects: [valve, valve-wheel, bottle]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: turn/f9/turn-crank
  label: turn
  task: turn-crank
  group: f9
  initial: turn/f9/turn-crank-initial.jpg
  final: turn/f9/turn-crank-final.jpg
  trajectory: turn/f9/turn-crank-trajectory.csv
  objects: [crank-box, crank, bottle]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: turn/f9/turn-crank-arm
  label: turn
  task: turn-crank
  group: f9
  initial: turn/f9/turn-crank-initial.jpg
  final: turn/f9/turn-crank-arm-final.jpg
  trajectory: turn/f9/turn-crank-arm-trajectory.csv
  objects: [crank-box, crank, bottle]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: open/f10/open-drawer
  label: open
  task: open-drawer
  group: f10
  initial: open/f10/open-drawer-initial.jpg
  final: open/f10/open-drawer-final.jpg
  trajectory: open/f10/open-drawer-trajectory.csv
  objects: [cabinet, drawer, ball, sponge]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: open/f10/open-drawer-arm
  label: open
  task: open-drawer
  group: f10
  initial: open/f10/open-drawer-initial.jpg
  final: open/f10/open-drawer-arm-final.jpg
  trajectory: open/f10/open-drawer-arm-trajectory.csv
  objects: [cabinet, drawer, ball, sponge]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: open/f10/open-lid
  label: open
  task: open-lid
  group: f10
  initial: open/f10/open-lid-initial.jpg
  final: open/f10/open-lid-final.jpg
  trajectory: open/f10/open-lid-trajectory.csv
  objects: [box, lid, book, sponge]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: open/f10/open-lid-arm
  label: open
  task: open-lid
  group: f10
  initial: open/f10/open-lid-initial.jpg
  final: open/f10/open-lid-arm-final.jpg
  trajectory: open/f10/open-lid-arm-trajectory.csv
  objects: [box, lid, book, sponge]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: open/f10/open-sliding-panel
  label: open
  task: open-sliding-panel
  group: f10
  initial: open/f10/open-sliding-panel-initial.jpg
  final: open/f10/open-sliding-panel-final.jpg
  trajectory: open/f10/open-sliding-panel-trajectory.csv
  objects: [housing, sliding-panel, mug, ball]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: open/f10/open-sliding-panel-arm
  label: open
  task: open-sliding-panel
  group: f10
  initial: open/f10/open-sliding-panel-initial.jpg
  final: open/f10/open-sliding-panel-arm-final.jpg
  trajectory: open/f10/open-sliding-panel-arm-trajectory.csv
  objects: [housing, sliding-panel, mug, ball]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: open/f10/open-door
  label: open
  task: open-door
  group: f10
  initial: open/f10/open-door-initial.jpg
  final: open/f10/open-door-final.jpg
  trajectory: open/f10/open-door-trajectory.csv
  objects: [cupboard, door, book, mug]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: open/f10/open-door-arm
  label: open
  task: open-door
  group: f10
  initial: open/f10/open-door-initial.jpg
  final: open/f10/open-door-arm-final.jpg
  trajectory: open/f10/open-door-arm-trajectory.csv
  objects: [cupboard, door, book, mug]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: close/f10/close-drawer
  label: close
  task: close-drawer
  group: f10
  initial: close/f10/close-drawer-initial.jpg
  final: close/f10/close-drawer-final.jpg
  trajectory: close/f10/close-drawer-trajectory.csv
  objects: [cabinet, drawer, bottle]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: close/f10/close-drawer-arm
  label: close
  task: close-drawer
  group: f10
  initial: close/f10/close-drawer-initial.jpg
  final: close/f10/close-drawer-arm-final.jpg
  trajectory: close/f10/close-drawer-arm-trajectory.csv
  objects: [cabinet, drawer, bottle]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: close/f10/close-lid
  label: close
  task: close-lid
  group: f10
  initial: close/f10/close-lid-initial.jpg
  final: close/f10/close-lid-final.jpg
  trajectory: close/f10/close-lid-trajectory.csv
  objects: [box, lid, ball]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: close/f10/close-lid-arm
  label: close
  task: close-lid
  group: f10
  initial: close/f10/close-lid-initial.jpg
  final: close/f10/close-lid-arm-final.jpg
  trajectory: close/f10/close-lid-arm-trajectory.csv
  objects: [box, lid, ball]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: close/f10/close-sliding-panel
  label: close
  task: close-sliding-panel
  group: f10
  initial: close/f10/close-sliding-panel-initial.jpg
  final: close/f10/close-sliding-panel-final.jpg
  trajectory: close/f10/close-sliding-panel-trajectory.csv
  objects: [housing, sliding-panel, sponge]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: close/f10/close-sliding-panel-arm
  label: close
  task: close-sliding-panel
  group: f10
  initial: close/f10/close-sliding-panel-initial.jpg
  final: close/f10/close-sliding-panel-arm-final.jpg
  trajectory: close/f10/close-sliding-panel-arm-trajectory.csv
  objects: [housing, sliding-panel, sponge]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: close/f10/close-door
  label: close
  task: close-door
  group: f10
  initial: close/f10/close-door-initial.jpg
  final: close/f10/close-door-final.jpg
  trajectory: close/f10/close-door-trajectory.csv
  objects: [cupboard, door, sponge, bottle]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: close/f10/close-door-arm
  label: close
  task: close-door
  group: f10
  initial: close/f10/close-door-initial.jpg
  final: close/f10/close-door-arm-final.jpg
  trajectory: close/f10/close-door-arm-trajectory.csv
  objects: [cupboard, door, sponge, bottle]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: push/f10/push-cube
  label: push
  task: push-cube
  group: f10
  initial: push/f10/push-cube-initial.jpg
  final: push/f10/push-cube-final.jpg
  trajectory: push/f10/push-cube-trajectory.csv
  objects: [cube, sponge]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: push/f10/push-cube-arm
  label: push
  task: push-cube
  group: f10
  initial: push/f10/push-cube-initial.jpg
  final: push/f10/push-cube-arm-final.jpg
  trajectory: push/f10/push-cube-arm-trajectory.csv
  objects: [cube, sponge]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: push/f10/push-puck
  label: push
  task: push-puck
  group: f10
  initial: push/f10/push-puck-initial.jpg
  final: push/f10/push-puck-final.jpg
  trajectory: push/f10/push-puck-trajectory.csv
  objects: [puck, mug]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: push/f10/push-puck-arm
  label: push
  task: push-puck
  group: f10
  initial: push/f10/push-puck-initial.jpg
  final: push/f10/push-puck-arm-final.jpg
  trajectory: push/f10/push-puck-arm-trajectory.csv
  objects: [puck, mug]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: push/f10/push-bar
  label: push
  task: push-bar
  group: f10
  initial: push/f10/push-bar-initial.jpg
  final: push/f10/push-bar-final.jpg
  trajectory: push/f10/push-bar-trajectory.csv
  objects: [bar, bottle]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: push/f10/push-bar-arm
  label: push
  task: push-bar
  group: f10
  initial: push/f10/push-bar-initial.jpg
  final: push/f10/push-bar-arm-final.jpg
  trajectory: push/f10/push-bar-arm-trajectory.csv
  objects: [bar, bottle]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: push/f10/push-box-to-corner
  label: push
  task: push-box-to-corner
  group: f10
  initial: push/f10/push-box-to-corner-initial.jpg
  final: push/f10/push-box-to-corner-final.jpg
  trajectory: push/f10/push-box-to-corner-trajectory.csv
  objects: [box, corner-walls, bottle, ball]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: push/f10/push-box-to-corner-arm
  label: push
  task: push-box-to-corner
  group: f10
  initial: push/f10/push-box-to-corner-initial.jpg
  final: push/f10/push-box-to-corner-arm-final.jpg
  trajectory: push/f10/push-box-to-corner-arm-trajectory.csv
  objects: [box, corner-walls, bottle, ball]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: press/f10/press-side-button
  label: press
  task: press-side-button
  group: f10
  initial: press/f10/press-side-button-initial.jpg
  final: press/f10/press-side-button-final.jpg
  trajectory: press/f10/press-side-button-trajectory.csv
  objects: [button-box, button, ball]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: press/f10/press-side-button-arm
  label: press
  task: press-side-button
  group: f10
  initial: press/f10/press-side-button-initial.jpg
  final: press/f10/press-side-button-arm-final.jpg
  trajectory: press/f10/press-side-button-arm-trajectory.csv
  objects: [button-box, button, ball]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: press/f10/press-console-button
  label: press
  task: press-console-button
  group: f10
  initial: press/f10/press-console-button-initial.jpg
  final: press/f10/press-console-button-final.jpg
  trajectory: press/f10/press-console-button-trajectory.csv
  objects: [console, button, bottle, mug]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: press/f10/press-console-button-arm
  label: press
  task: press-console-button
  group: f10
  initial: press/f10/press-console-button-initial.jpg
  final: press/f10/press-console-button-arm-final.jpg
  trajectory: press/f10/press-console-button-arm-trajectory.csv
  objects: [console, button, bottle, mug]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: press/f10/press-rocker
  label: press
  task: press-rocker
  group: f10
  initial: press/f10/press-rocker-initial.jpg
  final: press/f10/press-rocker-final.jpg
  trajectory: press/f10/press-rocker-trajectory.csv
  objects: [switch-box, rocker, mug, sponge]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: press/f10/press-rocker-arm
  label: press
  task: press-rocker
  group: f10
  initial: press/f10/press-rocker-initial.jpg
  final: press/f10/press-rocker-arm-final.jpg
  trajectory: press/f10/press-rocker-arm-trajectory.csv
  objects: [switch-box, rocker, mug, sponge]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: press/f10/press-lever
  label: press
  task: press-lever
  group: f10
  initial: press/f10/press-lever-initial.jpg
  final: press/f10/press-lever-final.jpg
  trajectory: press/f10/press-lever-trajectory.csv
  objects: [lever-base, lever, book]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: press/f10/press-lever-arm
  label: press
  task: press-lever
  group: f10
  initial: press/f10/press-lever-initial.jpg
  final: press/f10/press-lever-arm-final.jpg
  trajectory: press/f10/press-lever-arm-trajectory.csv
  objects: [lever-base, lever, book]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: pick-place/f10/place-on-plate
  label: pick-place
  task: place-on-plate
  group: f10
  initial: pick-place/f10/place-on-plate-initial.jpg
  final: pick-place/f10/place-on-plate-final.jpg
  trajectory: pick-place/f10/place-on-plate-trajectory.csv
  objects: [cube, plate, ball]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: pick-place/f10/place-on-plate-arm
  label: pick-place
  task: place-on-plate
  group: f10
  initial: pick-place/f10/place-on-plate-initial.jpg
  final: pick-place/f10/place-on-plate-arm-final.jpg
  trajectory: pick-place/f10/place-on-plate-arm-trajectory.csv
  objects: [cube, plate, ball]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: pick-place/f10/place-in-bin
  label: pick-place
  task: place-in-bin
  group: f10
  initial: pick-place/f10/place-in-bin-initial.jpg
  final: pick-place/f10/place-in-bin-final.jpg
  trajectory: pick-place/f10/place-in-bin-trajectory.csv
  objects: [can, bin, book]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: pick-place/f10/place-in-bin-arm
  label: pick-place
  task: place-in-bin
  group: f10
  initial: pick-place/f10/place-in-bin-initial.jpg
  final: pick-place/f10/place-in-bin-arm-final.jpg
  trajectory: pick-place/f10/place-in-bin-arm-trajectory.csv
  objects: [can, bin, book]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: pick-place/f10/place-on-shelf
  label: pick-place
  task: place-on-shelf
  group: f10
  initial: pick-place/f10/place-on-shelf-initial.jpg
  final: pick-place/f10/place-on-shelf-final.jpg
  trajectory: pick-place/f10/place-on-shelf-trajectory.csv
  objects: [block, shelf, ball]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: pick-place/f10/place-on-shelf-arm
  label: pick-place
  task: place-on-shelf
  group: f10
  initial: pick-place/f10/place-on-shelf-initial.jpg
  final: pick-place/f10/place-on-shelf-arm-final.jpg
  trajectory: pick-place/f10/place-on-shelf-arm-trajectory.csv
  objects: [block, shelf, ball]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: pick-place/f10/place-on-pad
  label: pick-place
  task: place-on-pad
  group: f10
  initial: pick-place/f10/place-on-pad-initial.jpg
  final: pick-place/f10/place-on-pad-final.jpg
  trajectory: pick-place/f10/place-on-pad-trajectory.csv
  objects: [disc, target-pad, ball, sponge]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: pick-place/f10/place-on-pad-arm
  label: pick-place
  task: place-on-pad
  group: f10
  initial: pick-place/f10/place-on-pad-initial.jpg
  final: pick-place/f10/place-on-pad-arm-final.jpg
  trajectory: pick-place/f10/place-on-pad-arm-trajectory.csv
  objects: [disc, target-pad, ball, sponge]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: turn/f10/turn-knob
  label: turn
  task: turn-knob
  group: f10
  initial: turn/f10/turn-knob-initial.jpg
  final: turn/f10/turn-knob-final.jpg
  trajectory: turn/f10/turn-knob-trajectory.csv
  objects: [dial-plate, knob, ball, sponge]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: turn/f10/turn-knob-arm
  label: turn
  task: turn-knob
  group: f10
  initial: turn/f10/turn-knob-initial.jpg
  final: turn/f10/turn-knob-arm-final.jpg
  trajectory: turn/f10/turn-knob-arm-trajectory.csv
  objects: [dial-plate, knob, ball, sponge]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: turn/f10/turn-faucet
  label: turn
  task: turn-faucet
  group: f10
  initial: turn/f10/turn-faucet-initial.jpg
  final: turn/f10/turn-faucet-final.jpg
  trajectory: turn/f10/turn-faucet-trajectory.csv
  objects: [faucet, faucet-handle, book]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: none
- id: turn/f10/turn-faucet-arm
  label: turn
  task: turn-faucet
  group: f10
  initial: turn/f10/turn-faucet-initial.jpg
  final: turn/f10/turn-faucet-arm-final.jpg
  trajectory: turn/f10/turn-faucet-arm-trajectory.csv
  objects: [faucet, faucet-handle, book]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: none
- id: turn/f10/turn-valve
  label: turn
  task: turn-valve
  group: f10
  initial: turn/f10/turn-valve-initial.jpg
  final: turn/f10/turn-valve-final.jpg
  trajectory: turn/f10/turn-valve-trajectory.csv
  objects: [valve, valve-wheel, mug, ball]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: turn/f10/turn-valve-arm
  label: turn
  task: turn-valve
  group: f10
  initial: turn/f10/turn-valve-initial.jpg
  final: turn/f10/turn-valve-arm-final.jpg
  trajectory: turn/f10/turn-valve-arm-trajectory.csv
  objects: [valve, valve-wheel, mug, ball]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
- id: turn/f10/turn-crank
  label: turn
  task: turn-crank
  group: f10
  initial: turn/f10/turn-crank-initial.jpg
  final: turn/f10/turn-crank-final.jpg
  trajectory: turn/f10/turn-crank-trajectory.csv
  objects: [crank-box, crank, sponge, mug]
  arm_initial: false
  arm_final: false
  complete: true
  repetition: 1
  split: test
- id: turn/f10/turn-crank-arm
  label: turn
  task: turn-crank
  group: f10
  initial: turn/f10/turn-crank-initial.jpg
  final: turn/f10/turn-crank-arm-final.jpg
  trajectory: turn/f10/turn-crank-arm-trajectory.csv
  objects: [crank-box, crank, sponge, mug]
  arm_initial: false
  arm_final: true
  complete: true
  repetition: 1
  split: test
