# A new user's scene, written from the README alone in session 16: a blue book taken off a tray
# that stands up to 2 cm from where it should, and set down aside (Op.2). Its first draft had the
# book's 12 cm side across the fingers, which open 8 cm: refused on 15 seeds of 20, "held" with
# the fingers 7.8 cm apart inside it on the other 5 (on seed 3 the arm, withdrawn straight up,
# hid it from every check). The set-up now refuses it on every seed, a check names the robot's
# links when they hide a region (README, "A new user's book"); turned, as below, it is held.
format: contact-executive/scene/1
scene: book_tray
description: take a book off a tray and set it aside
draws:
  tray_offset: {polar: [0.0, 0.02]}
  book_mass: {uniform: [0.2, 0.6]}
objects:
  tray:
    part: tray
    half_extents_m: [0.10, 0.12]
    rgba: [0.85, 0.85, 0.8, 1.0]
    pose: {position_m: [0.3, 0.0, 0.0], offset_m: $tray_offset}
  book:
    part: box
    half_extents_m: [0.06, 0.03, 0.012]   # 6 cm across the fingers (the object's y)
    mass_kg: $book_mass
    rgba: [0.1, 0.3, 0.6, 1.0]
    pose: {relative_to: tray, position_m: [0.0, 0.0, 0.016]}
    held: {hand: right}
places:
  aside: [0.30, -0.25, 0.0]
regions:
  book: book
  tray: tray
  table: table
skills:
  take_book_off: {skill: take_off, hand: right, object: book, to: aside}
truths:
  book_off:
    all:
      - {not: {contact: [book, tray]}}
      - {farther: [book, tray], beyond_m: 0.15}
