// analysis sources land here
