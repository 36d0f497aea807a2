"""translator: JSON-LD (and URDF) robot models -> typed fact tables, each row traced to its source."""
