"""Collision risk (CPA/TCPA), encounter classification and the COLREGs behaviours."""
