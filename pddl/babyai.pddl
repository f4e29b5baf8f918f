; BabyAI (minigrid) domain for egocentric planning: rooms of a grid world behind doors, objects to fetch and place.
;
; Written for egoagent (issue 15) in the style of pddl/alfred.pddl. Navigation is abstract: a `region` is a
; connected stretch of floor the agent knows (open doors join rooms into one region; closed and locked doors, and
; objects standing in front of a door, separate them). The skill layer finds the primitive path by breadth-first
; search over the known cells, so the problem holds a handful of regions and objects, not every cell.
;  - (reachable ?t ?r): the agent can stand in region ?r facing thing ?t (an object with a free neighbour cell in
;    ?r; a door whose side cell is in ?r).
;  - (blocks ?i ?d): item ?i stands on the cell in front of door ?d, so nobody passes (no (clear ?d)). Picking
;    it up (unblock) frees that side; the skill then puts it down out of the way (drop). The item can be reached
;    from its own side, or from the door's cell once the door is open.
;  - One flat type `thing` for objects and doors (isItem / isDoor tell them apart): the project's engines map
;    plans back over flat types.
;  - (achieved ?c): clause ?c of the stage was already done; its goal is then that fact.
;  - A locked door opens with a held key of its colour (keyOf); opening a box replaces it by its contents, which
;    the agent sees only after opening it (so boxes are exploration anchors, as are closed doors and the frontier
;    spots of the known floor: see egoagent/planning/explore.py for the ExploreAct copies).
;  - didFace, didPickup, didOpen and didPut record that the action happened: BabyAI's verifier checks the action
;    itself (a door opened by this toggle, an object dropped next to the other), not a state left behind, so the
;    goal of each stage of an ordered mission is stated over them, fresh at the stage's start.
(define (domain babyai)
  (:requirements :strips :typing :negative-preconditions :existential-preconditions)
  (:types
    region spot thing clause - object
  )
  (:predicates
    (at ?r - region)
    (spotIn ?s - spot ?r - region)
    (reachable ?t - thing ?r - region)
    (connects ?d - thing ?from - region ?to - region)
    (open ?d - thing)
    (locked ?d - thing)
    (blocks ?i - thing ?d - thing)
    (clear ?d - thing)
    (blocker ?i - thing)
    (keyOf ?k - thing ?d - thing)
    (isBox ?b - thing)
    (isItem ?i - thing)
    (isDoor ?d - thing)
    (holding ?i - thing)
    (handEmpty)
    (match ?t - thing ?c - clause)
    (matchFixed ?t - thing ?c - clause)
    (achieved ?c - clause)
    (didFace ?t - thing)
    (didPickup ?i - thing)
    (didOpen ?d - thing)
    (didPut ?i - thing ?t - thing)
    (scouted ?s - spot)
    (unvisited ?x - object)
    (explored)
  )

  ; Walk from one region to another through an open door.
  (:action move
    :parameters (?from - region ?to - region ?d - thing)
    :precondition (and (at ?from) (connects ?d ?from ?to) (open ?d) (clear ?d))
    :effect (and (not (at ?from)) (at ?to)))

  ; Stand next to a thing, facing it ("go to the red ball").
  (:action face
    :parameters (?t - thing ?r - region)
    :precondition (and (at ?r) (reachable ?t ?r))
    :effect (didFace ?t))

  (:action pickup
    :parameters (?i - thing ?r - region)
    :precondition (and (at ?r) (reachable ?i ?r) (isItem ?i) (handEmpty) (not (blocker ?i)))
    :effect (and (holding ?i) (not (handEmpty)) (not (reachable ?i ?r)) (didPickup ?i)))

  ; Pick up the item that stands in front of a door: that side of the door is free afterwards.
  (:action unblock
    :parameters (?i - thing ?d - thing ?r - region)
    :precondition (and (at ?r) (reachable ?i ?r) (handEmpty) (blocks ?i ?d))
    :effect (and (holding ?i) (not (handEmpty)) (not (reachable ?i ?r)) (didPickup ?i)
                 (not (blocks ?i ?d)) (not (blocker ?i)) (clear ?d) (reachable ?d ?r)))

  ; Put the held item down on a free cell out of the way.
  (:action drop
    :parameters (?i - thing ?r - region)
    :precondition (and (at ?r) (holding ?i))
    :effect (and (not (holding ?i)) (handEmpty) (reachable ?i ?r)))

  ; Put the held item down on a free cell next to a thing.
  (:action putNext
    :parameters (?i - thing ?t - thing ?r - region)
    :precondition (and (at ?r) (holding ?i) (reachable ?t ?r))
    :effect (and (not (holding ?i)) (handEmpty) (reachable ?i ?r) (didPut ?i ?t)))

  (:action openDoor
    :parameters (?d - thing ?r - region)
    :precondition (and (at ?r) (reachable ?d ?r) (isDoor ?d) (not (open ?d)) (not (locked ?d)))
    :effect (and (open ?d) (didOpen ?d)))

  (:action unlockDoor
    :parameters (?d - thing ?k - thing ?r - region)
    :precondition (and (at ?r) (reachable ?d ?r) (locked ?d) (holding ?k) (keyOf ?k ?d))
    :effect (and (open ?d) (not (locked ?d)) (didOpen ?d)))

  (:action closeDoor
    :parameters (?d - thing ?r - region)
    :precondition (and (at ?r) (reachable ?d ?r) (open ?d))
    :effect (not (open ?d)))

  ; Open a box: it is replaced by what it holds (seen only afterwards).
  (:action openBox
    :parameters (?b - thing ?r - region)
    :precondition (and (at ?r) (reachable ?b ?r) (isBox ?b))
    :effect (not (reachable ?b ?r)))

  ; Go and look at a spot where the known floor meets unseen cells.
  (:action scout
    :parameters (?s - spot ?r - region)
    :precondition (and (at ?r) (spotIn ?s ?r))
    :effect (scouted ?s))
)
