name: loo
description: >
  Plain leave-one-out over the whole library: every demonstration is a target and every other
  demonstration, of any skill, participant or object, is a candidate. It works on any library
  (it needs no field but the label).
label_field: label
