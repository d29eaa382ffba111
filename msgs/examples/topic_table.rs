fn main() {
    print!("{}", usv_msgs::topics::markdown_table());
}
