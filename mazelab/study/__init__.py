"""Studies: many independent twin runs, executed locally or on Ray, compared with statistics."""
