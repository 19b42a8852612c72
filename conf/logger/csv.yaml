backend: csv
csv: true
