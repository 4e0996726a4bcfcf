# sweep_results: figures and reports regenerated from the database (issue 4).
