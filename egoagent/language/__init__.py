"""Language: a free-form task description in English -> task type, parameters and PDDL goal."""
