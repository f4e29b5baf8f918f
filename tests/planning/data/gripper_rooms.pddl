; A gripper robot in rooms, to test the exploration extension on a domain other than ALFRED.
(define (domain gripper-rooms)
  (:requirements :strips :typing :negative-preconditions :equality)
  (:types room ball - object)
  (:predicates (at-robby ?r - room) (at ?b - ball ?r - room) (holding ?b - ball) (holdsAny)
               (connected ?a - room ?b - room) (unvisited ?x - object) (explored))
  (:action move
    :parameters (?from - room ?to - room)
    :precondition (and (at-robby ?from) (connected ?from ?to) (not (= ?from ?to)))
    :effect (and (not (at-robby ?from)) (at-robby ?to)))
  (:action pick
    :parameters (?b - ball ?r - room)
    :precondition (and (at ?b ?r) (at-robby ?r) (not (holdsAny)))
    :effect (and (holding ?b) (holdsAny) (not (at ?b ?r))))
  (:action drop
    :parameters (?b - ball ?r - room)
    :precondition (and (holding ?b) (at-robby ?r))
    :effect (and (at ?b ?r) (not (holding ?b)) (not (holdsAny)))))
