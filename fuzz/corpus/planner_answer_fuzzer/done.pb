2

finished