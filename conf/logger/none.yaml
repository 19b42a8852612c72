backend: none
csv: false
