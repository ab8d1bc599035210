"""The dfhunt block library (installed as :mod:`dfhunt.nonlinearities`)."""
