// C64x core model: see core.h (issue 3).
