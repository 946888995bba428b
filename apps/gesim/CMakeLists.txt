# gesim command-line tool
