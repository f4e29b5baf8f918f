; A corridor of cells with lamps, for testing the generic IER loop on a world that is not ALFRED.
(define (domain corridor)
  (:requirements :strips :typing)
  (:types cell lamp)
  (:predicates
    (at ?c - cell)
    (adj ?a - cell ?b - cell)
    (lampAt ?l - lamp ?c - cell)
    (on ?l - lamp)
    (unvisited ?x - object)
    (explored))
  (:action move
    :parameters (?from - cell ?to - cell)
    :precondition (and (at ?from) (adj ?from ?to))
    :effect (and (not (at ?from)) (at ?to)))
  (:action switchOn
    :parameters (?c - cell ?l - lamp)
    :precondition (and (at ?c) (lampAt ?l ?c))
    :effect (on ?l)))
