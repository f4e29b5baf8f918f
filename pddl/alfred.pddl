; ALFRED household domain for egocentric planning.
;
; Derived from the domain of Liu, Palacios and Muise, "Egocentric Planning for Scalable Embodied Task
; Achievement" (NeurIPS 2023), Listing 1, and completed for every skill of egoagent's simulator.
; Changes from the paper, and why:
;  - Navigation is abstract: `move` goes between key locations (poses where something relevant was seen, and
;    frontier poses not yet visited). The skill layer expands it into MoveAhead/Rotate/Look primitives by graph
;    search, so the paper's `conn`/`movement` facts (one per pose pair) are not needed and problems stay small.
;  - There is a single agent, so the paper's `?agent0` parameter is dropped: (atLocation ?l).
;  - The paper's `(unknown ?l)` is named `unvisited` (unified-planning's reader takes `unknown` for contingent-
;    planning syntax) and `(explore)` is named `explored`. Neither appears in any action here: the exploration
;    problem adds ExploreAct copies of the exploration actions (see egoagent/planning/explore.py).
;  - Object properties are per instance (heatable ?o, canContain ?r ?o, ...) instead of per item type with
;    itemtype parameters: it keeps actions at 2-3 parameters, which pyperplan's naive grounding needs. Item types
;    remain, as constants `<Class>Type`, for goals that are existential over classes (the paper's Listing 2).
;  - Movable receptacles (bowl, mug, pot, ...) are objects that can hold objects, as in ALFRED's own PDDL:
;    (inReceptacleObject ?o ?m); carrying the bowl carries what is in it.
;  - heatObject, coolObject and cleanObject are high-level skills (microwave, fridge, sink with faucet), and
;    putObject into an openable receptacle opens it first: the skill layer expands each into primitives.
(define (domain alfred)
  (:requirements :strips :typing :negative-preconditions :equality :existential-preconditions)
  (:types
    location receptacle obj itemtype - object
  )
  (:predicates
    (atLocation ?l - location)
    (receptacleAtLocation ?r - receptacle ?l - location)
    (objectAtLocation ?o - obj ?l - location)
    (inReceptacle ?o - obj ?r - receptacle)
    (inReceptacleObject ?o - obj ?m - obj)
    (isInReceptacle ?o - obj)
    (objectType ?o - obj ?t - itemtype)
    (receptacleType ?r - receptacle ?t - itemtype)
    (canContain ?r - receptacle ?o - obj)
    (canContainObject ?m - obj ?o - obj)
    (pickupable ?o - obj)
    (isReceptacleObject ?m - obj)
    (openable ?r - receptacle)
    (isOpen ?r - receptacle)
    (holds ?o - obj)
    (holdsAny)
    (toggleable ?o - obj)
    (isToggled ?o - obj)
    (heatable ?o - obj)
    (coolable ?o - obj)
    (cleanable ?o - obj)
    (sliceable ?o - obj)
    (isHeated ?o - obj)
    (isCooled ?o - obj)
    (isCleaned ?o - obj)
    (isSliced ?o - obj)
    (heater ?r - receptacle)
    (cooler ?r - receptacle)
    (cleaner ?r - receptacle)
    (slicer ?k - obj)
    (unvisited ?x - object)
    (explored)
  )

  ; Go from one key location to another (the skill layer finds the primitive path).
  (:action move
    :parameters (?from - location ?to - location)
    :precondition (and (atLocation ?from) (not (= ?from ?to)))
    :effect (and (not (atLocation ?from)) (atLocation ?to)))

  ; Pick up an object lying free (not in any receptacle).
  (:action pickupObject
    :parameters (?l - location ?o - obj)
    :precondition (and (atLocation ?l) (objectAtLocation ?o ?l) (pickupable ?o)
                       (not (isInReceptacle ?o)) (not (holdsAny)))
    :effect (and (not (objectAtLocation ?o ?l)) (holds ?o) (holdsAny)))

  ; Pick up an object from a receptacle.
  (:action pickupObjectFrom
    :parameters (?l - location ?o - obj ?r - receptacle)
    :precondition (and (atLocation ?l) (objectAtLocation ?o ?l) (inReceptacle ?o ?r) (pickupable ?o)
                       (not (holdsAny)))
    :effect (and (not (objectAtLocation ?o ?l)) (not (inReceptacle ?o ?r)) (not (isInReceptacle ?o))
                 (holds ?o) (holdsAny)))

  ; Pick up an object from a movable receptacle (an apple out of a bowl).
  (:action pickupObjectFromObject
    :parameters (?l - location ?o - obj ?m - obj)
    :precondition (and (atLocation ?l) (objectAtLocation ?o ?l) (inReceptacleObject ?o ?m) (pickupable ?o)
                       (not (holdsAny)))
    :effect (and (not (objectAtLocation ?o ?l)) (not (inReceptacleObject ?o ?m)) (not (isInReceptacle ?o))
                 (holds ?o) (holdsAny)))

  ; Put the held object on or in a receptacle (the skill opens an openable receptacle first).
  (:action putObject
    :parameters (?l - location ?o - obj ?r - receptacle)
    :precondition (and (atLocation ?l) (receptacleAtLocation ?r ?l) (holds ?o) (canContain ?r ?o))
    :effect (and (not (holds ?o)) (not (holdsAny)) (inReceptacle ?o ?r) (isInReceptacle ?o)
                 (objectAtLocation ?o ?l)))

  ; Put the held object into a movable receptacle standing at the location.
  (:action putObjectInObject
    :parameters (?l - location ?o - obj ?m - obj)
    :precondition (and (atLocation ?l) (objectAtLocation ?m ?l) (isReceptacleObject ?m) (not (holds ?m))
                       (holds ?o) (canContainObject ?m ?o))
    :effect (and (not (holds ?o)) (not (holdsAny)) (inReceptacleObject ?o ?m) (isInReceptacle ?o)
                 (objectAtLocation ?o ?l)))

  ; Open a closed receptacle (also the exploration action that looks inside it).
  (:action openObject
    :parameters (?l - location ?r - receptacle)
    :precondition (and (atLocation ?l) (receptacleAtLocation ?r ?l) (openable ?r) (not (isOpen ?r)))
    :effect (isOpen ?r))

  (:action closeObject
    :parameters (?l - location ?r - receptacle)
    :precondition (and (atLocation ?l) (receptacleAtLocation ?r ?l) (openable ?r) (isOpen ?r))
    :effect (not (isOpen ?r)))

  (:action toggleOn
    :parameters (?l - location ?o - obj)
    :precondition (and (atLocation ?l) (objectAtLocation ?o ?l) (toggleable ?o) (not (isToggled ?o)))
    :effect (isToggled ?o))

  (:action toggleOff
    :parameters (?l - location ?o - obj)
    :precondition (and (atLocation ?l) (objectAtLocation ?o ?l) (toggleable ?o) (isToggled ?o))
    :effect (not (isToggled ?o)))

  ; Skill: put the held object in the microwave, run it, take the object back.
  (:action heatObject
    :parameters (?l - location ?o - obj ?r - receptacle)
    :precondition (and (atLocation ?l) (receptacleAtLocation ?r ?l) (heater ?r) (holds ?o) (heatable ?o))
    :effect (isHeated ?o))

  ; Skill: put the held object in the fridge, close it, take the object back.
  (:action coolObject
    :parameters (?l - location ?o - obj ?r - receptacle)
    :precondition (and (atLocation ?l) (receptacleAtLocation ?r ?l) (cooler ?r) (holds ?o) (coolable ?o))
    :effect (isCooled ?o))

  ; Skill: put the held object in the sink basin, run the faucet, take the object back.
  (:action cleanObject
    :parameters (?l - location ?o - obj ?r - receptacle)
    :precondition (and (atLocation ?l) (receptacleAtLocation ?r ?l) (cleaner ?r) (holds ?o) (cleanable ?o))
    :effect (isCleaned ?o))

  ; Slice an object with the knife in hand.
  (:action sliceObject
    :parameters (?l - location ?o - obj ?k - obj)
    :precondition (and (atLocation ?l) (objectAtLocation ?o ?l) (sliceable ?o) (holds ?k) (slicer ?k)
                       (not (isSliced ?o)))
    :effect (isSliced ?o))
)
